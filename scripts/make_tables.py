"""Collect an ablation multirun into the paper's table layout: `tables.md` and `tables.tex`.

    python scripts/make_tables.py <multirun dir> [--out DIR] [--fps measure|none] [--device auto]
        [--fps-iters 3] [--no-baseline]

The layout (rows, failed / missing cells, FPS, the same-input baseline columns) is
`uad.ablation_tables`; this is its command line (`--help` prints the layout's documentation).
"""

from __future__ import annotations

import sys

from uad.ablation_tables import main

if __name__ == "__main__":
    sys.exit(0 if main() else 1)
