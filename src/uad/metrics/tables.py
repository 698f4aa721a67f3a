"""Metric dicts (from `PlanningMetrics.compute()`) -> tables in the paper's layout (pure functions).

* `protocol_table`: one protocol, rows = methods, L2 (m) / Collision (%) / Intersection (%) at
  1 s, 2 s, 3 s, Avg (Tab. 1). The Intersection columns always hold the BEV-Planner intersection,
  as Tab. 1 repeats it in its NoAvg and TemAvg blocks; they are left out when no row has one.
* `protocol_tables`: the three protocol tables with headings.
* `command_table`: Avg L2 / Avg Col per command plus overall, with sample counts (Tab. 7).
* `braking_table`: the same on the samples where the expert brakes for an obstacle vs the others.
* `comparison_table`: model minus its same-input baseline, Avg L2 / Avg Col, overall, per command
  and on the braking split.
* `latex_table`: the booktabs variant of `protocol_table` for the ablation scripts.
Missing or NaN values print as "-"; a null value (None: ground truth the source lacks, e.g. a raw
log's collision) prints as "n/a", never as 0; a string value prints as is (make_tables.py: "failed",
"missing"); a value with a `std` and `n` > 1 (make_tables.py's mean over seeds) prints as "mean ± std".
Extra columns (`lead` before the metrics, `trail` after them: {title: one cell per row}) carry an
ablation's switches and FPS; in `latex_table` their cells are LaTeX source.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from uad.metrics.aggregate import HORIZONS, PROTOCOL_KEYS, check_protocol

TITLES = {
    "uniad": "NoAvg (UniAD protocol)",
    "temavg": "TemAvg (ST-P3 / VAD protocol)",
    "bevplanner": "BEV-Planner protocol (collision at 0.1 m, yawed box)",
}
COMMAND_COLUMNS = (
    ("straight", "go straight"),
    ("left", "turn left"),
    ("right", "turn right"),
    ("", "Overall"),
)
BREAKDOWN_COLUMNS = (("braking", "expert brakes for an obstacle"), ("not_braking", "other samples"))
_SUFFIXES = [f"{h}s" for h in HORIZONS] + ["avg"]
NOT_AVAILABLE = "n/a"


def _columns(rows: Mapping[str, Mapping], protocol: str) -> list[tuple[str, list[str]]]:
    """(group title, metric keys) of the table; Intersection only when some row has it."""
    check_protocol(protocol)
    key = PROTOCOL_KEYS[protocol]
    groups = [
        ("L2 (m)", [f"{key}/l2_{s}" for s in _SUFFIXES]),
        ("Collision (%)", [f"{key}/col_{s}" for s in _SUFFIXES]),
    ]
    inter = [f"bevplanner/int_{s}" for s in _SUFFIXES]
    if any(inter[-1] in r for r in rows.values()):
        groups.append(("Intersection (%)", inter))
    return groups


def lookup(metrics: Mapping, key: str):
    """The cell value of `key`: "n/a" where the metric is null (not available), None where absent."""
    if key in metrics and metrics[key] is None:
        return NOT_AVAILABLE
    return metrics.get(key)


def _fmt(value, digits: int, tex: bool = False) -> str:
    if isinstance(value, str):
        return value
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    std = getattr(value, "std", None)
    if std is not None and getattr(value, "n", 1) > 1 and not math.isnan(std):
        sep = r"$\pm$" if tex else " ± "
        return f"{float(value):.{digits}f}{sep}{std:.{digits}f}"
    return f"{float(value):.{digits}f}"


format_cell = _fmt  # one cell of these tables (make_tables.py's extra columns)


def protocol_table(
    rows: Mapping[str, Mapping],
    protocol: str = "uniad",
    digits: int = 2,
    row_header: str = "Method",
    lead: Mapping[str, Sequence[str]] | None = None,
    trail: Mapping[str, Sequence[str]] | None = None,
) -> str:
    """Markdown table, one row per method: {"UAD (ours)": metrics, "Mean trajectory": ...}."""
    groups = _columns(rows, protocol)
    lead, trail = dict(lead or {}), dict(trail or {})
    metric_head = [f"{title} {s.replace('avg', 'Avg')}" for title, keys in groups for s in _SUFFIXES]
    head = [row_header, *lead, *metric_head, *trail]
    align = [":---"] + [":---:"] * len(lead) + ["---:"] * (len(metric_head) + len(trail))
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(align) + "|"]
    for i, (name, metrics) in enumerate(rows.items()):
        cells = [_fmt(lookup(metrics, k), digits) for _, keys in groups for k in keys]
        extra = [[str(c[i]) for c in lead.values()], [str(c[i]) for c in trail.values()]]
        lines.append("| " + " | ".join([name, *extra[0], *cells, *extra[1]]) + " |")
    return "\n".join(lines)


def protocol_tables(
    rows: Mapping[str, Mapping], protocols=("uniad", "temavg", "bevplanner"), digits: int = 2
) -> str:
    """The per-protocol tables under Markdown headings, with each protocol's sample count."""
    parts = []
    for protocol in protocols:
        n = next(iter(rows.values()), {}).get(f"{PROTOCOL_KEYS[protocol]}/n")
        count = f" — {int(n)} samples" if n is not None and not math.isnan(n) else ""
        parts.append(f"### {TITLES[protocol]}{count}\n\n{protocol_table(rows, protocol, digits)}")
    return "\n\n".join(parts) + "\n"


def command_table(
    rows: Mapping[str, Mapping], protocol: str = "uniad", digits: int = 2, columns=COMMAND_COLUMNS
) -> str:
    """Tab. 7 layout: per command (and overall) Avg. L2 (m) and Avg. Col. (%), sample counts in the header.

    `columns` are (key prefix, title) pairs: another grouping of the same flat metrics."""
    check_protocol(protocol)
    key = PROTOCOL_KEYS[protocol]
    first = next(iter(rows.values()), {})
    head = ["Method"]
    for group, title in columns:
        n = first.get(f"{_prefix(group)}{key}/n")
        count = f" ({int(n)} samples)" if _number(n) else ""
        head += [f"{title}{count} Avg. L2 (m)", f"{title} Avg. Col. (%)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join([":---"] + ["---:"] * (len(head) - 1)) + "|"]
    for name, metrics in rows.items():
        cells = []
        for group, _ in columns:
            cells += [
                _fmt(lookup(metrics, f"{_prefix(group)}{key}/l2_avg"), digits),
                _fmt(lookup(metrics, f"{_prefix(group)}{key}/col_avg"), digits),
            ]
        lines.append("| " + " | ".join([name, *cells]) + " |")
    return "\n".join(lines) + "\n"


def braking_table(rows: Mapping[str, Mapping], flag: str = "braking", digits: int = 2) -> str:
    """Avg L2 / Avg Col (NoAvg) of every row where the expert brakes for an obstacle and elsewhere
    (keys of `uad.metrics.FlagBreakdown`); "" when no row has them (a source without the flag)."""
    if not any(f"{flag}/noavg/n" in m for m in rows.values()):
        return ""
    return command_table(rows, "uniad", digits, columns=BREAKDOWN_COLUMNS)


def comparison_table(model: Mapping, baseline: Mapping, digits: int = 2) -> str:
    """Model minus baseline (NoAvg Avg L2 in m, Avg Col in %; negative = the model is better), overall,
    per command and, when both carry it, on the braking split."""
    columns = [COMMAND_COLUMNS[-1], *COMMAND_COLUMNS[:-1]]
    columns += [c for c in BREAKDOWN_COLUMNS if f"{c[0]}/noavg/n" in model and f"{c[0]}/noavg/n" in baseline]
    head = [""]
    for group, title in columns:
        n = model.get(f"{_prefix(group)}noavg/n")
        head.append(f"{title} ({int(n)})" if _number(n) else title)
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join([":---"] + ["---:"] * len(columns)) + "|"]
    for quantity, title in (("l2_avg", "ΔL2 Avg (m)"), ("col_avg", "ΔCol. Avg (%)")):
        cells = []
        for group, _ in columns:
            a, b = (lookup(m, f"{_prefix(group)}noavg/{quantity}") for m in (model, baseline))
            if NOT_AVAILABLE in (a, b):
                cells.append(NOT_AVAILABLE)
            else:
                cells.append(f"{float(a) - float(b):+.{digits}f}" if _number(a) and _number(b) else "-")
        lines.append("| " + " | ".join([title, *cells]) + " |")
    return "\n".join(lines) + "\n"


def _prefix(group: str) -> str:
    return f"{group}/" if group else ""


def latex_table(
    rows: Mapping[str, Mapping],
    protocol: str = "uniad",
    row_header: str = "Method",
    caption: str | None = None,
    label: str | None = None,
    digits: int = 2,
    bold_best: bool = True,
    lead: Mapping[str, Sequence[str]] | None = None,
    trail: Mapping[str, Sequence[str]] | None = None,
) -> str:
    """booktabs LaTeX table in the layout of `protocol_table`; the lowest value per column in bold."""
    groups = _columns(rows, protocol)
    lead, trail = dict(lead or {}), dict(trail or {})
    keys = [k for _, ks in groups for k in ks]
    best = {}
    for k in keys:
        values = [float(m[k]) for m in rows.values() if _number(m.get(k))]
        best[k] = round(min(values), digits) if values else None
    spec = "l|" + "c" * len(lead) + "|" * bool(lead) + "|".join("cccc" for _ in groups) + "|c" * len(trail)
    lines = [r"\begin{table}[t]", r"\centering"]
    if caption:
        lines.append(rf"\caption{{{caption}}}")
    lines += [
        rf"\begin{{tabular}}{{{spec}}}",
        r"\toprule",
        " & ".join(
            [rf"\multirow{{2}}{{*}}{{{_tex(h)}}}" for h in [row_header, *lead]]
            + [rf"\multicolumn{{4}}{{c}}{{{_tex(title)} $\downarrow$}}" for title, _ in groups]
            + [rf"\multirow{{2}}{{*}}{{{_tex(h)}}}" for h in trail]
        )
        + r" \\",
        " & " * (1 + len(lead))
        + " & ".join("1s & 2s & 3s & Avg." for _ in groups)
        + " &" * len(trail)
        + r" \\",
        r"\midrule",
    ]
    for i, (name, metrics) in enumerate(rows.items()):
        cells = []
        for k in keys:
            text = _fmt(lookup(metrics, k), digits, tex=True)
            is_best = (
                bold_best
                and _number(metrics.get(k))
                and best[k] is not None
                and round(float(metrics[k]), digits) == best[k]
            )
            cells.append(rf"\textbf{{{text}}}" if is_best and len(rows) > 1 else text)
        extra = [[str(c[i]) for c in lead.values()], [str(c[i]) for c in trail.values()]]
        lines.append(" & ".join([_tex(name), *extra[0], *cells, *extra[1]]) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}"]
    if label:
        lines.append(rf"\label{{{label}}}")
    lines.append(r"\end{table}")
    return "\n".join(lines) + "\n"


def _number(value) -> bool:
    return value is not None and not isinstance(value, str) and not math.isnan(float(value))


def _tex(text: str) -> str:
    """Escape the LaTeX specials that occur in method names and titles."""
    for char, escaped in (
        ("\\", r"\textbackslash{}"),
        ("&", r"\&"),
        ("%", r"\%"),
        ("_", r"\_"),
        ("#", r"\#"),
    ):
        text = text.replace(char, escaped)
    return text
