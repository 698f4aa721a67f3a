"""An ablation multirun collected into the paper's table (`scripts/make_tables.py` is its command line).

Each job dir `<dir>/<num>/` names its row in `.hydra/overrides.yaml` (`+rows/<table>=<row>`) and its
seed in `.hydra/config.yaml`; the row order, labels and switch columns come from
`uad.ablations.TABLES`. Every row of the paper's table is printed: a row whose jobs all left no
`metrics.json` reads "failed" (the reason from its log when there is one), a row no job ran reads
"missing". Then, for every row against the table's reference row (the full method), the paired
difference of Avg L2 and Avg collision with a 95 % bootstrap interval, and the paper's claims about
the table, each reproduced / contradicted / inconclusive; then the list of jobs.

Modules: `jobs` (job dirs -> rows and seeds), `seeds` (mean ± std cells), `paired` (paired
differences and their bootstrap), `claims` (verdicts), `layout` (the paper's layouts, Markdown and
LaTeX), `fps` (inference speed of a row's model), `cli` (the command line).
"""

from uad.ablation_tables.cli import main

__all__ = ["main"]
