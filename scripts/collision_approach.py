"""How a closed-loop agent came into its collisions (`uad.closed_loop.collision_approach`):

    python scripts/collision_approach.py <closed-loop run dir> [...] [--agent uad]

For each kind of collision over the runs: how many, the mean ego speed at contact, how many came after
braking (speed at contact under 0.8 x the fastest of the 2 s before) and the slowest speed the last
plan before contact asked for.
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path

import numpy as np

from uad.closed_loop.collision_approach import BRAKED_RATIO, LOOK_BACK_S, run_approaches


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("runs", nargs="+", type=Path, help="scripts/closed_loop.py run directories")
    parser.add_argument("--agent", default="uad")
    args = parser.parse_args(argv)
    by_kind = defaultdict(list)
    for run in args.runs:
        for approach in run_approaches(run, args.agent):
            by_kind[approach["kind"]].append(approach)
    print(
        f"| collision | count | speed at contact (m/s) | braked before (< {BRAKED_RATIO:g} x the {LOOK_BACK_S:g} s peak) "
        "| slowest planned speed of the last plan (m/s) |"
    )
    print("|---|---:|---:|---:|---:|")
    for kind, rows in sorted(by_kind.items()):
        braked = sum(r["braked"] for r in rows)
        print(
            f"| {kind} | {len(rows)} | {np.mean([r['speed'] for r in rows]):.1f} | {braked} of {len(rows)} | "
            f"{np.mean([r['planned_min'] for r in rows]):.1f} |"
        )
    if not by_kind:
        print("| none | 0 | – | – | – |")


if __name__ == "__main__":
    main()
