"""The paired closed-loop comparison of two recipes on hand-made route JSONs: the estimate, the
two-level interval, the script's table and the errors."""

import json

import pytest

from train_helpers import REPO, run_script
from uad.closed_loop.compare import compare_recipes, route_values, seed_means

ROUTES = ("r-0", "r-1", "r-2")


def write_run(path, scores, agent="uad"):
    folder = path / "closed_loop" / agent
    folder.mkdir(parents=True)
    for route, ds in zip(ROUTES, scores):
        (folder / f"{route}.json").write_text(
            json.dumps({"route": route, "ds": ds, "rc": 2 * ds, "penalty": 1.0})
        )
    return path


@pytest.fixture
def recipes(tmp_path):
    # recipe A is B + 2 on every route of seed 0 and B + 4 on every route of seed 1
    b = [write_run(tmp_path / f"b{k}", s) for k, s in enumerate([(10, 20, 30), (5, 15, 25)])]
    a = [write_run(tmp_path / f"a{k}", s) for k, s in enumerate([(12, 22, 32), (9, 19, 29)])]
    return a, b


def test_difference_pairs_seeds_and_routes_and_the_interval_resamples_seeds(recipes):
    a, b = recipes
    paired = compare_recipes(a, b)
    assert paired.per_seed == (2.0, 4.0) and paired.mean == 3.0 and paired.samples == 3
    # routes of one seed all differ by the same amount: only the seed draw moves a replicate
    assert (paired.low, paired.high) == (2.0, 4.0)
    assert seed_means(a) == [22.0, 19.0] and compare_recipes(a, b, "rc").mean == 6.0
    routes, values = route_values(a[0].parent / "a0" / "closed_loop")  # the closed_loop folder works too
    assert list(routes) == list(ROUTES) and list(values) == [12.0, 22.0, 32.0]


def test_script_prints_the_table(recipes):
    a, b = recipes
    args = ["--a", *map(str, a), "--b", *map(str, b), "--names", "noise", "plain", "--metrics", "ds"]
    out = run_script(["scripts/closed_loop_compare.py", *args], REPO)
    assert out.returncode == 0, out.stderr
    assert (
        "| ds | 22.00 / 19.00 | 20.50 ± 2.12 | 20.00 / 15.00 | 17.50 ± 3.54 | +3.00 [+2.00, +4.00] | +2.00, +4.00 |"
        in out.stdout
    )


def test_script_compares_another_agent_of_the_b_runs(recipes, tmp_path):
    """--agent-b: the checkpoint against a baseline driven in the same runs (same seeds, same data)."""
    a, _ = recipes
    b = [
        write_run(tmp_path / f"mlp{k}", s, "ego_state_mlp") for k, s in enumerate([(10, 20, 30), (5, 15, 25)])
    ]
    args = ["--a", *map(str, a), "--b", *map(str, b), "--agent-b", "ego_state_mlp", "--metrics", "ds"]
    out = run_script(["scripts/closed_loop_compare.py", *args], REPO)
    assert out.returncode == 0, out.stderr
    assert "| +3.00 [+2.00, +4.00] | +2.00, +4.00 |" in out.stdout
    out = run_script(["scripts/closed_loop_compare.py", *args[:-4], "--metrics", "ds"], REPO)
    assert out.returncode != 0 and "no route JSON of agent 'uad'" in out.stderr


def test_errors_name_the_run_the_metric_and_the_seed_count(recipes, tmp_path):
    a, b = recipes
    with pytest.raises(FileNotFoundError, match=r"no route JSON of agent 'uad' under .*empty"):
        route_values(tmp_path / "empty")
    with pytest.raises(ValueError, match=r"metric='score' must be one of"):
        route_values(a[0], "score")
    with pytest.raises(KeyError, match=r"r-0.json has no key 'outside_share'"):
        route_values(a[0], "outside_share")
    with pytest.raises(
        ValueError, match=r"one run per training seed in each recipe, in the same seed order \(got 2 and 1\)"
    ):
        compare_recipes(a, b[:1])


def test_a_run_record_reads_like_the_route_jsons(recipes, tmp_path):
    """A summary's `per_route` (a run's summary.json, or a committed record of it) gives the values
    the route JSONs give, so a comparison can be rerun from records alone."""
    a, _ = recipes
    names, values = route_values(a[0])
    record = tmp_path / "record.json"
    per_route = {n: {"ds": float(v), "end": "completed"} for n, v in zip(names, values)}
    record.write_text(json.dumps({"uad": {"ds": float(values.mean()), "per_route": per_route}}))
    names2, values2 = route_values(record)
    assert list(names2) == list(names) and list(values2) == list(values)
    run = tmp_path / "summary_only" / "closed_loop"
    run.mkdir(parents=True)
    (run / "summary.json").write_text(record.read_text())
    assert list(route_values(run.parent)[1]) == list(values)
    run_record = tmp_path / "run_record.json"  # what uad.run_record writes for a closed-loop run
    run_record.write_text(json.dumps({"kind": "closed_loop", "metrics": json.loads(record.read_text())}))
    assert list(route_values(run_record)[1]) == list(values)
    with pytest.raises(KeyError, match="no per_route of agent 'expert'"):
        route_values(record, agent="expert")
