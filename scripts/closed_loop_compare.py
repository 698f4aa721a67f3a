"""Paired closed-loop comparison of two recipes over training seeds and routes:

    python scripts/closed_loop_compare.py --a <run dir seed 1> <seed 2> ... --b <run dir seed 1> <seed 2> ...

Each run dir is the output of one `scripts/closed_loop.py` run (one checkpoint); the k-th run of --a
and of --b are the same training seed. `--agent-b` compares another agent of B's runs (a baseline
fitted on the same data as the checkpoint, `baselines_fit.run=checkpoint`). Prints each recipe's mean ± std over seeds and a - b with its
95 % interval (`uad.closed_loop.compare`) for the driving score, route completion and the penalty.
"""

from __future__ import annotations

import argparse

import numpy as np

from uad.closed_loop.compare import compare_routes, recipe_routes


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--a", nargs="+", required=True, help="recipe A: one closed-loop run dir per seed")
    parser.add_argument("--b", nargs="+", required=True, help="recipe B: the same seeds, same order")
    parser.add_argument("--names", nargs=2, default=["A", "B"], help="row names of the two recipes")
    parser.add_argument("--agent", default="uad", help="the agent compared (of both recipes)")
    parser.add_argument(
        "--agent-b", default=None, help="recipe B's agent, if another (e.g. ego_state_mlp beside uad)"
    )
    parser.add_argument("--metrics", nargs="+", default=["ds", "rc", "penalty"])
    args = parser.parse_args(argv)
    name_a, name_b = args.names
    print(
        f"| metric | {name_a} (per seed) | {name_a} mean ± std | {name_b} (per seed) | {name_b} mean ± std "
        f"| {name_a} − {name_b} [95 % CI] | Δ per seed |"
    )
    print("|---|---|---:|---|---:|---:|---|")
    for metric in args.metrics:
        cells, recipes = [], []
        for runs, agent in ((args.a, args.agent), (args.b, args.agent_b or args.agent)):
            routes = recipe_routes(runs, metric, agent)  # each run's route JSONs read once
            means = [float(values.mean()) for _, values in routes.values()]
            spread = np.std(means, ddof=1) if len(means) > 1 else 0.0
            cells += [" / ".join(f"{m:.2f}" for m in means), f"{np.mean(means):.2f} ± {spread:.2f}"]
            recipes.append(routes)
        paired = compare_routes(*recipes, label=f"the runs of {args.a} and {args.b}")
        print(f"| {metric} | {' | '.join(cells)} | {paired.cell()} | {paired.per_seed_cell()} |")


if __name__ == "__main__":
    main()
