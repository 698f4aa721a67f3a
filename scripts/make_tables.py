"""Collect an ablation multirun into the paper's table layout: `tables.md` and `tables.tex`.

    python scripts/make_tables.py <multirun dir> [--out DIR] [--fps measure|none] [--device auto]
        [--fps-iters 3] [--no-baseline] [--bootstrap 2000] [--ci-seed 0]

The layout (rows, mean ± std over seeds, failed / missing cells, FPS, the same-input baseline
columns), the paired differences against the full method with their bootstrap intervals and the
verdicts on the paper's claims are `uad.ablations`; this is the command line of `uad.ablations.cli`
(`--help` prints its documentation).
"""

from __future__ import annotations

import sys

from uad.ablations.cli import main

if __name__ == "__main__":
    sys.exit(0 if main() else 1)
