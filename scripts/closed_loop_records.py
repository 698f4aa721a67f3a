"""Closed-loop tables from committed run records:

    python scripts/closed_loop_records.py docs/results/records/driving_val.yaml [...]

A manifest names the rows of one table: each a committed closed-loop record (the `record.json` that a
`scripts/closed_loop.py` run writes, copied under `docs/results/records/`) and one agent of it. The
command prints the table `closed_loop.py` prints, one row per entry, and with `pooled: true` one line
over all the rows' routes (mean DS and every route short of DS 100). The docs quote its output
verbatim after a `<!-- records: <manifest> -->` line; `tests/test_closed_loop_records.py` checks it.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import yaml

from uad.closed_loop.report import summary_table

REPO = Path(__file__).resolve().parents[1]


def load_rows(manifest: Path) -> dict:
    """Row title -> the agent's summary in its record (with `per_route`)."""
    spec = yaml.safe_load(Path(manifest).read_text())
    rows = {}
    for i, row in enumerate(spec.get("rows") or []):
        missing = {"name", "record", "agent"} - set(row)
        if missing:
            raise KeyError(f"{manifest}: row {i} lacks {sorted(missing)}")
        path = REPO / row["record"]
        if not path.is_file():
            raise FileNotFoundError(f"{manifest}: row {row['name']!r}: no record {path}")
        record = json.loads(path.read_text())
        if record.get("kind") != "closed_loop" or row["agent"] not in record.get("metrics", {}):
            raise ValueError(
                f"{manifest}: row {row['name']!r}: {path} is no closed-loop record of agent {row['agent']!r}"
            )
        rows[row["name"]] = record["metrics"][row["agent"]]
    if not rows:
        raise ValueError(f"{manifest}: no rows")
    return rows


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
    rows = load_rows(manifest)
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
