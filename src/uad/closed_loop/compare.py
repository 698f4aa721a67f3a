"""Two recipes closed loop, several training seeds each: the paired driving-score difference.

Why: across training seeds of one recipe the driving score moves by about ±3 (docs/closed_loop.md),
so one checkpoint per recipe cannot rank two recipes. Every run drives the same routes, so the
difference can be paired by (training seed, route), and the interval is the same two-level bootstrap
as the ablation tables' (`uad.ablations.paired.paired_difference`: draw the seeds with
replacement, resample each drawn seed's routes): it excludes 0 only when the seeds agree.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from uad.ablations.paired import Paired, paired_difference

METRICS = ("ds", "rc", "rc_in_lanes", "penalty", "outside_share")  # per-route keys of a route JSON


def route_values(
    run_dir: str | Path, metric: str = "ds", agent: str = "uad"
) -> tuple[np.ndarray, np.ndarray]:
    """Route names [R] and their `metric` [R] of one `scripts/closed_loop.py` run, from its route JSONs
    (`<run_dir>/closed_loop/<agent>/<route>.json`; `run_dir` may also be the `closed_loop` folder), or
    from a summary JSON's `per_route` (a run's `summary.json` or a committed run record)."""
    if metric not in METRICS:
        raise ValueError(f"closed-loop compare: metric={metric!r} must be one of {METRICS}")
    run_dir = Path(run_dir)
    if run_dir.is_file():
        return _summary_values(run_dir, metric, agent)
    folder = next((d for d in (run_dir / "closed_loop" / agent, run_dir / agent) if d.is_dir()), None)
    files = sorted(folder.glob("*.json")) if folder else []
    summary = run_dir / "closed_loop" / "summary.json"
    if not files and summary.is_file():
        return _summary_values(summary, metric, agent)
    if not files:
        raise FileNotFoundError(
            f"closed-loop compare: no route JSON of agent {agent!r} under {run_dir} "
            f"(expected {run_dir / 'closed_loop' / agent}/<route>.json)"
        )
    routes, values = [], []
    for f in files:
        route = json.loads(f.read_text())
        if metric not in route:
            raise KeyError(f"closed-loop compare: {f} has no key {metric!r}")
        routes.append(route["route"])
        values.append(float(route[metric]))
    return np.array(routes), np.array(values)


def _summary_values(path: Path, metric: str, agent: str) -> tuple[np.ndarray, np.ndarray]:
    data = json.loads(path.read_text())
    if data.get("kind") == "closed_loop":  # a run record (uad.run_record): the summaries are its metrics
        data = data.get("metrics", {})
    per_route = data.get(agent, {}).get("per_route")
    if not per_route:
        raise KeyError(f"closed-loop compare: {path} has no per_route of agent {agent!r}")
    names = sorted(per_route)
    return np.array(names), np.array([float(per_route[n][metric]) for n in names])


def recipe_routes(
    runs: list, metric: str = "ds", agent: str = "uad"
) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """{seed index k: (route names [R], `metric` [R])} of one recipe's runs, read once."""
    return {k: route_values(r, metric, agent) for k, r in enumerate(runs)}


def seed_means(runs: list, metric: str = "ds", agent: str = "uad") -> list[float]:
    """The route-set mean of `metric` for each run (one per training seed)."""
    return [float(values.mean()) for _, values in recipe_routes(runs, metric, agent).values()]


def compare_routes(
    a: dict, b: dict, n_boot: int = 2000, rng_seed: int = 0, label: str = "the two recipes' runs"
) -> Paired:
    """a - b paired by (seed, route) on two `recipe_routes` results of the same seeds."""
    if len(a) != len(b) or not a:
        raise ValueError(
            f"closed-loop compare: one run per training seed in each recipe, in the same seed order "
            f"(got {len(a)} and {len(b)})"
        )
    paired = paired_difference(a, b, n_boot=n_boot, rng_seed=rng_seed)
    if paired is None:
        raise ValueError(f"closed-loop compare: {label} share no route")
    return paired


def compare_recipes(
    runs_a: list, runs_b: list, metric: str = "ds", agent: str = "uad", n_boot: int = 2000, rng_seed: int = 0
) -> Paired:
    """a - b paired by (seed, route): the k-th run of each list is training seed k of its recipe."""
    return compare_routes(
        recipe_routes(runs_a, metric, agent),
        recipe_routes(runs_b, metric, agent),
        n_boot,
        rng_seed,
        label=f"the runs of {runs_a} and {runs_b}",
    )
