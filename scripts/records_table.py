"""Results tables from committed run records:

    python scripts/records_table.py docs/results/records/driving_val.yaml [...]

A manifest names the rows of one table: each a committed closed-loop record (the `record.json` that a
`scripts/closed_loop.py` run writes, copied under `docs/results/records/`) and one agent of it. The
command prints the table `closed_loop.py` prints, one row per entry, and with `pooled: true` one line
over all the rows' routes (mean DS and every route short of DS 100).

A row may name `records:` instead, one per training seed (seed order); the table is then over seeds
(each seed's DS, mean ± std of DS, RC, penalty and the share outside lanes, infractions per km over
the seeds' pooled distance, route ends summed), and `compare:` entries (`{a: <row>, b: <row>}`) print
a − b paired by (seed, route) with the two-level bootstrap of `scripts/closed_loop_compare.py`. A
seed-free agent (constant velocity) lists its one record once per seed. Records that score junction
passages (`turns`) add their table: in lane over reached per command, summed over the seeds.

A manifest of `kind: open_loop` names train or eval records (`record.json` of `train.py` /
`eval.py`) instead: each row `records:` (one per seed) and the `metrics:` prefix it reads
(`eval/noavg`, a train record's model under NoAvg, by default; `noavg` in an eval record;
`[eval/]same_input_baseline/noavg` the baseline that reads the model's own non-camera inputs, of
which train records before 2026-12-22 hold the averages only; `[eval/]baseline/<name>/noavg` any
evaluated baseline, in records from 2026-12-23 on), printed as L2 and collision per horizon (or the manifest's `columns:`, e.g. `[l2_avg, col_avg]`), mean ± std over the
seeds; a metric a source cannot have (null in the record) is "n/a".

A manifest of `kind: rank_correlation` pairs, per checkpoint, an open-loop record (`open_loop:`, its
`metrics:` prefix as above) with a closed-loop one (`closed_loop:`, `agent:` uad by default): the table
of L2, collision and DS, and Spearman's rho of each open-loop metric with DS over the checkpoints, with
a bootstrap interval (`uad.metrics.rank_correlation`).

The docs quote the output verbatim after a `<!-- records: <manifest> -->` line;
`tests/test_records_table.py` checks it.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import yaml

from uad.closed_loop.compare import compare_routes
from uad.closed_loop.report import PER_KM, summary_table, table_head

REPO = Path(__file__).resolve().parents[1]


def load_rows(manifest: Path) -> dict:
    """Row title -> the agent's summary in its record (with `per_route`); for a row of `records`,
    the list of its seeds' summaries."""
    spec = yaml.safe_load(Path(manifest).read_text())
    rows = {}
    for i, row in enumerate(spec.get("rows") or []):
        missing = {"name", "agent"} - set(row)
        if not {"record", "records"} & set(row):
            missing.add("record")
        if missing:
            raise KeyError(f"{manifest}: row {i} lacks {sorted(missing)}")
        if "records" in row:
            rows[row["name"]] = [_summary(manifest, row, path) for path in row["records"]]
        else:
            rows[row["name"]] = _summary(manifest, row, row["record"])
    if not rows:
        raise ValueError(f"{manifest}: no rows")
    seeded = {isinstance(r, list) for r in rows.values()}
    if len(seeded) > 1:
        raise ValueError(f"{manifest}: rows give either `record` or `records` (one per seed), not both kinds")
    return rows


def _summary(manifest: Path, row: dict, record: str) -> dict:
    path = REPO / record
    if not path.is_file():
        raise FileNotFoundError(f"{manifest}: row {row['name']!r}: no record {path}")
    data = json.loads(path.read_text())
    if data.get("kind") != "closed_loop" or row["agent"] not in data.get("metrics", {}):
        raise ValueError(
            f"{manifest}: row {row['name']!r}: {path} is no closed-loop record of agent {row['agent']!r}"
        )
    return data["metrics"][row["agent"]]


def _mean_std(values: list, scale: float = 1.0, digits: int = 1) -> str:
    values = scale * np.asarray(values, dtype=float)
    spread = np.std(values, ddof=1) if len(values) > 1 else 0.0
    return f"{values.mean():.{digits}f} ± {spread:.{digits}f}"


def seeds_table(rows: dict) -> str:
    """Markdown: one row per recipe over its training seeds."""
    head = (
        "| agent | seeds | DS per seed | DS | RC | penalty | outside lanes | "
        + " | ".join(t for _, t in PER_KM)
        + " | completed / blocked / timeout / deviated |"
    )
    lines = table_head(head)
    for name, seeds in rows.items():
        km = sum(s["km"] for s in seeds)
        per_km = [sum(s["counts"][k] for s in seeds) / max(km, 1e-9) for k, _ in PER_KM]
        per_seed = " / ".join(f"{s['ds']:.1f}" for s in seeds)
        ends = [
            sum(s["ends"][k] for s in seeds) for k in ("completed", "blocked", "timeout", "route_deviation")
        ]
        lines.append(
            f"| {name} | {len(seeds)} | {per_seed} | "
            f"**{_mean_std([s['ds'] for s in seeds])}** | {_mean_std([s['rc'] for s in seeds])} | "
            f"{_mean_std([s['penalty'] for s in seeds], digits=2)} | "
            f"{_mean_std([s['outside_share'] for s in seeds], scale=100.0)} % | "
            + " | ".join(f"{v:.2f}" for v in per_km)
            + f" | {' / '.join(str(e) for e in ends)} |"
        )
    return "\n".join(lines)


def seeds_turn_table(rows: dict) -> str:
    """Markdown: junction passages driven in lane over those reached, per command, summed over each
    row's seeds (records from before the turn-level score hold no `turns`: "" when any lacks them)."""
    if not all("turns" in s for seeds in rows.values() for s in seeds):
        return ""
    commands = list(next(iter(rows.values()))[0]["turns"])
    head = (
        "| agent | "
        + " | ".join(f"{c}: in lane / reached" for c in commands)
        + " | collided | left the lane |"
    )
    lines = table_head(head)
    for name, seeds in rows.items():
        total = {
            c: {
                k: sum(s["turns"][c][k] for s in seeds)
                for k in ("in_lane", "passages", "collided", "left_lane")
            }
            for c in commands
        }
        cells = [
            f"{t['in_lane']} / {t['passages']}"
            + (f" ({100 * t['in_lane'] / t['passages']:.0f} %)" if t["passages"] else "")
            for t in total.values()
        ]
        collided = sum(t["collided"] for t in total.values())
        left = sum(t["left_lane"] for t in total.values())
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {collided} | {left} |")
    return "\n".join(lines)


def compare_lines(manifest: Path, rows: dict, compare: list) -> str:
    """a − b in DS for each `compare` entry, paired by (seed, route)."""
    lines = []
    for entry in compare:
        a, b = entry.get("a"), entry.get("b")
        for side in (a, b):
            if side not in rows:
                raise KeyError(f"{manifest}: compare names {side!r}, which is no row of it")
        routes = [{k: _route_ds(s) for k, s in enumerate(rows[side])} for side in (a, b)]
        paired = compare_routes(*routes, label=f"{manifest}: {a!r} and {b!r}")
        if len(paired.per_seed) != len(routes[0]):
            raise ValueError(
                f"{manifest}: {a!r} and {b!r} share routes on {len(paired.per_seed)} of their "
                f"{len(routes[0])} seeds: the k-th records of both must drive the same route set"
            )
        lines.append(f"- {a} − {b}: DS {paired.cell()} (per seed {paired.per_seed_cell()})")
    return "\n".join(lines)


def _route_ds(summary: dict) -> tuple[np.ndarray, np.ndarray]:
    """Route names [R] and their DS [R] from a summary's `per_route` (already read with the record)."""
    names = sorted(summary["per_route"])
    return np.array(names), np.array([float(summary["per_route"][n]["ds"]) for n in names])


OPEN_LOOP_COLUMNS = (
    ("l2_1s", "L2 1 s"), ("l2_2s", "L2 2 s"), ("l2_3s", "L2 3 s"), ("l2_avg", "L2 Avg"),
    ("col_1s", "Col. 1 s"), ("col_2s", "Col. 2 s"), ("col_3s", "Col. 3 s"), ("col_avg", "Col. Avg"),
)  # fmt: skip


def open_loop_columns(manifest: Path, spec: dict) -> list:
    """The (key, title) columns a manifest asks for (every horizon by default)."""
    titles = dict(OPEN_LOOP_COLUMNS)
    keys = spec.get("columns") or list(titles)
    unknown = [k for k in keys if k not in titles]
    if unknown:
        raise ValueError(f"{manifest}: columns {unknown} are none of {list(titles)}")
    return [(k, titles[k]) for k in keys]


def open_loop_rows(manifest: Path, spec: dict, columns: list) -> dict:
    """Row title -> [{column key: value or None}] over its records (one per seed)."""
    rows = {}
    for i, row in enumerate(spec.get("rows") or []):
        missing = {"name", "records"} - set(row)
        if missing:
            raise KeyError(f"{manifest}: row {i} lacks {sorted(missing)}")
        keys = [k for k, _ in columns]
        rows[row["name"]] = [_open_loop_metrics(manifest, row, record, keys) for record in row["records"]]
    if not rows:
        raise ValueError(f"{manifest}: no rows")
    return rows


def _open_loop_metrics(manifest: Path, row: dict, record: str, keys: list) -> dict:
    """{key: value or None} of a train or eval record under the row's `metrics:` prefix."""
    prefix = row.get("metrics", "eval/noavg")
    path = REPO / record
    if not path.is_file():
        raise FileNotFoundError(f"{manifest}: row {row['name']!r}: no record {path}")
    data = json.loads(path.read_text())
    if data.get("kind") not in ("train", "eval"):
        raise ValueError(f"{manifest}: row {row['name']!r}: {path} is no train or eval record")
    absent = [f"{prefix}/{k}" for k in keys if f"{prefix}/{k}" not in data["metrics"]]
    if absent:
        raise KeyError(f"{manifest}: row {row['name']!r}: {path} has no {absent[0]}")
    return {k: data["metrics"][f"{prefix}/{k}"] for k in keys}


def open_loop_table(rows: dict, columns: list) -> str:
    """Markdown: L2 (m) and collision (%) per horizon, mean ± std over each row's seeds."""
    head = "| | seeds | L2 Avg per seed | " + " | ".join(t for _, t in columns) + " |"
    lines = [head, "|---|---:|---|" + "---:|" * len(columns)]
    for name, seeds in rows.items():
        cells = []
        for key, _ in columns:
            values = [s[key] for s in seeds]
            cells.append("n/a" if None in values else _mean_std(values, digits=2))
        per_seed = " / ".join("n/a" if s.get("l2_avg") is None else f"{s['l2_avg']:.2f}" for s in seeds)
        lines.append(f"| {name} | {len(seeds)} | {per_seed} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def rank_correlation_table(manifest: Path, spec: dict) -> str:
    """Markdown: each checkpoint's open-loop L2 / collision beside its DS, then Spearman's rho of each
    open-loop metric with DS over the checkpoints, with its bootstrap interval."""
    from uad.metrics.rank_correlation import rank_correlation

    points = []
    for i, row in enumerate(spec.get("rows") or []):
        missing = {"name", "open_loop", "closed_loop"} - set(row)
        if missing:
            raise KeyError(f"{manifest}: row {i} lacks {sorted(missing)}")
        metrics = _open_loop_metrics(manifest, row, row["open_loop"], ["l2_avg", "col_avg"])
        ds = _summary(manifest, {**row, "agent": row.get("agent", "uad")}, row["closed_loop"])["ds"]
        points.append((row["name"], metrics["l2_avg"], metrics["col_avg"], ds))
    if not points:
        raise ValueError(f"{manifest}: no rows")
    lines = ["| checkpoint | open-loop L2 Avg (m) | open-loop Col. Avg (%) | DS |", "|---|---:|---:|---:|"]
    lines += [f"| {name} | {l2:.2f} | {col:.2f} | {ds:.1f} |" for name, l2, col, ds in points]
    _, l2, col, ds = (np.array(v) for v in zip(*points))
    lines.append("\nSpearman's rho with DS over the checkpoints, 95 % bootstrap over them:\n")
    for title, values in (("open-loop L2 Avg", l2), ("open-loop Col. Avg", col)):
        lines.append(f"- {title}: {rank_correlation(values, ds).cell()}")
    return "\n".join(lines)


def pooled_line(rows: dict) -> str:
    """Mean DS over every route of the rows, and the routes short of DS 100 with their end."""
    routes = {name: r for s in rows.values() for name, r in s["per_route"].items()}
    mean = sum(r["ds"] for r in routes.values()) / len(routes)
    short = [
        f"{name} (DS {r['ds']:.1f}, {r['end']})" for name, r in sorted(routes.items()) if r["ds"] < 100.0
    ]
    return f"Pooled: {len(routes)} routes, mean DS {mean:.2f}; short of DS 100: {', '.join(short) or 'none'}"


def render(manifest: Path) -> str:
    spec = yaml.safe_load(Path(manifest).read_text())
    kind = spec.get("kind", "closed_loop")
    if kind == "open_loop":
        columns = open_loop_columns(manifest, spec)
        return open_loop_table(open_loop_rows(manifest, spec, columns), columns)
    if kind == "rank_correlation":
        return rank_correlation_table(manifest, spec)
    if kind != "closed_loop":
        raise ValueError(
            f"{manifest}: kind={kind!r} must be closed_loop (the default), open_loop or rank_correlation"
        )
    rows = load_rows(manifest)
    if isinstance(next(iter(rows.values())), list):
        text = seeds_table(rows)
        turns = seeds_turn_table(rows)
        if turns:
            text += "\n\nJunction passages over the seeds (uad.closed_loop.junctions):\n\n" + turns
        if spec.get("compare"):
            text += "\n\nPaired by (training seed, route), 95 % two-level bootstrap:\n\n"
            text += compare_lines(manifest, rows, spec["compare"])
        return text
    text = summary_table(rows)
    return text + ("\n\n" + pooled_line(rows) if spec.get("pooled") else "")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("manifests", nargs="+", help="YAML manifests under docs/results/records/")
    for manifest in parser.parse_args(argv).manifests:
        print(f"<!-- records: {manifest} -->\n{render(Path(manifest))}\n")


if __name__ == "__main__":
    main()
