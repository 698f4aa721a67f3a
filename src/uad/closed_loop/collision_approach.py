"""How the ego came into each collision: did it brake before contact, or drive on at a steady speed?

Why: a learned planner that collides because it braked too late needs a different remedy than one
that never brakes for the obstacle at all (what it sees does not reach the plan). The route JSONs of
`scripts/closed_loop.py` keep every tick's speed and planned speeds, so this is read from them.
"""

from __future__ import annotations

import json
from pathlib import Path

LOOK_BACK_S = 2.0  # s of ticks before the contact
BRAKED_RATIO = 0.8  # braked: contact speed below this fraction of the fastest speed of the look-back


def collision_approaches(route: dict) -> list[dict]:
    """route: one route JSON -> per collision {kind, actor_class, speed (m/s at contact), peak (the
    fastest of the look-back), braked (contact speed < BRAKED_RATIO x peak), planned_min (the slowest
    planned speed of the last plan before contact)}."""
    out = []
    for event in route["infractions"]:
        if not event["kind"].startswith("collision"):
            continue
        ticks = [k for k in route["ticks"] if event["time"] - LOOK_BACK_S <= k["t"] <= event["time"]]
        if not ticks:
            raise ValueError(f"route {route['route']}: no tick in the {LOOK_BACK_S} s before {event}")
        speed, peak = ticks[-1]["speed"], max(k["speed"] for k in ticks)
        plan = ticks[-1]["plan_speed"]
        out.append(
            {
                "kind": event["kind"],
                "actor_class": event.get("actor_class"),
                "speed": speed,
                "peak": peak,
                "braked": speed < BRAKED_RATIO * peak,
                "planned_min": min(plan) if isinstance(plan, list) else plan,
            }
        )
    return out


def run_approaches(run_dir: Path, agent: str = "uad") -> list[dict]:
    """Every collision of one closed-loop run directory (`<run>/closed_loop/<agent>/*.json`)."""
    routes = sorted((Path(run_dir) / "closed_loop" / agent).glob("*.json"))
    if not routes:
        raise FileNotFoundError(f"{run_dir}: no closed_loop/{agent}/*.json (a scripts/closed_loop.py run?)")
    return [a for path in routes for a in collision_approaches(json.loads(path.read_text()))]
