"""What an ablation table is made of: rows (the config each sweep job sets), a reference row (the full
method, which every other row is compared with) and the paper's claims as decidable comparisons."""

from __future__ import annotations

from dataclasses import dataclass, field

YES, NO = "✓", "-"
ROTATIONS = [90, 180, 270]
CLAIM_METRICS = ("l2", "col", "l2_1s", "l2_2s", "l2_3s", "col_1s", "col_2s", "col_3s")
COMMANDS = ("straight", "left", "right")


@dataclass(frozen=True)
class Row:
    key: str  # conf/rows/<table>/<key>.yaml, the sweep value of +rows/<table>
    name: str  # the row's label in the first column
    cells: tuple[str, ...] = ()  # descriptor cells after the label, one per Table.header entry
    values: dict = field(default_factory=dict)  # dotted config key -> value this row sets
    groups: dict = field(default_factory=dict)  # config group -> option this row selects


@dataclass(frozen=True)
class Claim:
    """One claim of the paper's text as a comparison the numbers decide: the paired difference
    `row - against` of `metric` (NoAvg, per sample: `l2` / `col` = Avg over 1/2/3 s, `l2_3s` = one
    horizon) is expected to have sign `sign` (-1: row lower). `command` restricts it to one command's
    samples (Tab. 7). Verdicts: `uad.ablations.verdicts`."""

    text: str  # the paper's words, with its numbers
    row: str
    against: str
    metric: str = "l2"
    sign: int = -1
    command: str | None = None


@dataclass(frozen=True)
class Table:
    name: str  # conf/ablation/<name>.yaml
    caption: str  # the paper's caption (shortened)
    label: str  # the paper's LaTeX label
    rows: tuple[Row, ...]
    header: tuple[str, ...] = ()  # descriptor column titles
    row_header: str = "#"
    fps: bool = False  # the paper reports FPS
    layout: str = "protocol"  # protocol (NoAvg, one block) | command (Tab. 7) | main (Tab. 1 blocks)
    reference: str = ""  # row key of the full method: every row's paired difference is against it
    claims: tuple[Claim, ...] = ()
    train_terms: tuple[str, ...] = ()  # logged training terms shown per row (train_terms.json)

    def __post_init__(self):
        keys = [r.key for r in self.rows]
        if self.reference and self.reference not in keys:
            raise ValueError(f"table {self.name!r}: reference {self.reference!r} is not a row ({keys})")
        for c in self.claims:
            bad = [k for k in (c.row, c.against) if k not in keys]
            if (
                bad
                or c.metric not in CLAIM_METRICS
                or c.sign not in (-1, 1)
                or c.command not in (None, *COMMANDS)
            ):
                raise ValueError(
                    f"table {self.name!r}: claim {c.text!r} names unknown rows {bad} or a bad metric "
                    f"{c.metric!r} (known {CLAIM_METRICS}), sign {c.sign} (-1 | 1) or command {c.command!r}"
                )

    def row(self, key: str) -> Row:
        for row in self.rows:
            if row.key == key:
                return row
        raise KeyError(f"table {self.name!r} has no row {key!r} (rows: {[r.key for r in self.rows]})")


def check(flag: bool) -> str:
    return YES if flag else NO
