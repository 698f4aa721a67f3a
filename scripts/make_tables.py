"""Collect an ablation multirun into the paper's table layout: `tables.md` and `tables.tex`.

    python scripts/make_tables.py <multirun dir> [--out DIR] [--fps measure|none] [--device auto]
        [--fps-iters 3] [--no-baseline] [--bootstrap 2000] [--ci-seed 0]

The layout (rows, mean ± std over seeds, failed / missing cells, FPS, the same-input baseline
columns), the paired differences against the full method with their bootstrap intervals and the
verdicts on the paper's claims are `uad.ablation_tables`; this is its command line (`--help` prints the
package's documentation).
"""

from __future__ import annotations

import sys

import uad.ablation_tables
from uad.ablation_tables import main

if __name__ == "__main__":
    sys.exit(0 if main(description=uad.ablation_tables.__doc__) else 1)
