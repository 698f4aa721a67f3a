"""The paper's ablation tables as data: which sweep job is which row, and what the row sets.

`conf/ablation/<table>.yaml` sweeps `+rows/<table>` over the row keys (in order) and `seed` over the
seeds (default 1,2,3), and each `conf/rows/<table>/<key>.yaml` holds exactly the row's values.
`scripts/make_tables.py` reads these specs to lay a multirun out like the paper, compare every row with
the table's `reference` row (the full method) and decide the paper's `claims`;
`tests/test_ablations.py` composes every job and checks it against `values` (dotted config keys the
row sets) and `groups` (config groups the row selects). Everything a row does not name comes from the
experiment (`uad_base` by default).

Modules: `spec` (Row, Claim, Table), `rows` (row builders), `claims` (the paper's claims per table),
`tables` (TABLES).
"""

from uad.ablations.spec import NO, ROTATIONS, YES, Claim, Row, Table
from uad.ablations.tables import TABLES, table_of

__all__ = ["NO", "ROTATIONS", "TABLES", "YES", "Claim", "Row", "Table", "table_of"]
