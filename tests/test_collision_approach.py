"""How the ego came into each collision (`uad.closed_loop.collision_approach`, scripts/collision_approach.py),
on route JSONs the test writes in the layout scripts/closed_loop.py writes them."""

from __future__ import annotations

import json

import pytest

from train_helpers import REPO, run_script
from uad.closed_loop.collision_approach import collision_approaches, run_approaches


def route(name: str, speeds: list[float], infractions: list[dict]) -> dict:
    """A route JSON with a tick every 0.5 s at the given speeds, each planning 1 m/s slower than it drives."""
    ticks = [{"t": 0.5 * i, "speed": v, "plan_speed": [v - 1.0, v - 0.5, v]} for i, v in enumerate(speeds)]
    return {"route": name, "infractions": infractions, "ticks": ticks}


STEADY = route(
    "steady", [4.0] * 10, [{"kind": "collision_pedestrian", "time": 4.5, "actor_class": "pedestrian"}]
)
BRAKING = route(
    "braking",
    [10.0, 10.0, 10.0, 10.0, 9.0, 7.0, 5.0, 3.0],
    [
        {"kind": "collision_vehicle", "time": 3.5, "actor_class": "car"},
        {"kind": "outside_lane", "time": 1.0},  # not a collision: not counted
    ],
)


def test_a_steady_drive_into_a_pedestrian_is_not_braking_and_a_slowing_one_is():
    (steady,) = collision_approaches(STEADY)
    assert steady == {
        "kind": "collision_pedestrian",
        "actor_class": "pedestrian",
        "speed": 4.0,
        "peak": 4.0,
        "braked": False,
        "planned_min": 3.0,
    }
    (braking,) = collision_approaches(BRAKING)
    # the 2 s before contact at 3.5 s: ticks 1.5-3.5 s, fastest 10 m/s, contact at 3 m/s < 0.8 x 10
    assert braking["speed"] == 3.0 and braking["peak"] == 10.0 and braking["braked"]
    assert braking["planned_min"] == 2.0
    with pytest.raises(ValueError, match="route empty: no tick in the 2.0 s before"):
        collision_approaches(route("empty", [], STEADY["infractions"]))


def test_script_counts_the_collisions_of_the_runs(tmp_path):
    for run, routes in (("a", [STEADY]), ("b", [STEADY, BRAKING])):
        folder = tmp_path / run / "closed_loop" / "uad"
        folder.mkdir(parents=True)
        for r in routes:
            (folder / f"{r['route']}.json").write_text(json.dumps(r))
    assert len(run_approaches(tmp_path / "b")) == 2
    with pytest.raises(FileNotFoundError, match="no closed_loop/expert/\\*.json"):
        run_approaches(tmp_path / "a", agent="expert")
    proc = run_script(["scripts/collision_approach.py", str(tmp_path / "a"), str(tmp_path / "b")], REPO)
    assert proc.returncode == 0, proc.stderr[-2000:]
    rows = {
        line.split("|")[1].strip(): line
        for line in proc.stdout.splitlines()
        if line.startswith("| collision_")
    }
    assert set(rows) == {"collision_pedestrian", "collision_vehicle"}
    assert "| collision_pedestrian | 2 | 4.0 | 0 of 2 | 3.0 |" == rows["collision_pedestrian"]
    assert "| collision_vehicle | 1 | 3.0 | 1 of 1 | 2.0 |" == rows["collision_vehicle"]
