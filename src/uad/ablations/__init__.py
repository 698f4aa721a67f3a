"""The paper's ablation tables: each one as a sweep (which job is which row, what the row sets) and
as the table collected from that sweep's job dirs.

The sweep: `conf/ablation/<table>.yaml` sweeps `+rows/<table>` over the row keys (in order) and `seed`
over the seeds (default 1,2,3), and each `conf/rows/<table>/<key>.yaml` holds exactly the row's values.
`tests/test_ablations.py` composes every job and checks it against `values` (dotted config keys the
row sets) and `groups` (config groups the row selects). Everything a row does not name comes from the
experiment (`uad_base` by default).

The collection (`scripts/make_tables.py`, the command line of `cli`): lays a multirun out like the
paper, compares every row with the table's `reference` row (the full method) and decides the paper's
`claims`.

Modules, the tables as data: `spec` (Row, Claim, Table), `rows` (row builders), `claims` (the paper's
claims per table), `tables` (TABLES). A multirun collected: `jobs` (job dirs -> rows and seeds),
`seeds` (mean ± std cells), `paired` (paired differences and their bootstrap), `verdicts` (each claim
reproduced / contradicted / inconclusive), `layout` (the paper's layouts, Markdown and LaTeX), `fps`
(inference speed of a row's model), `cli` (the command line). Importing the package loads the tables
as data only; the collection modules load the evaluation code they read.
"""

from uad.ablations.spec import NO, ROTATIONS, YES, Claim, Row, Table
from uad.ablations.tables import TABLES, table_of

__all__ = ["NO", "ROTATIONS", "TABLES", "YES", "Claim", "Row", "Table", "table_of"]
