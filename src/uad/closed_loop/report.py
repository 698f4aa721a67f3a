"""Closed-loop outputs: per-route JSON, a summary JSON and the Markdown table of agents side by side.

Layout under the run directory (like eval's metrics.json / tables.md):
`closed_loop/<agent>/<route>.json`, `closed_loop/<agent>/<route>.gif`, `closed_loop/summary.json`,
`closed_loop/summary.md`.
"""

from __future__ import annotations

import json
from pathlib import Path

from uad.closed_loop.junctions import OUTCOMES
from uad.closed_loop.score import RouteResult

PER_KM = (
    ("collision_pedestrian", "Ped./km"),
    ("collision_vehicle", "Veh./km"),
    ("collision_static", "Static/km"),
)


def write_route(result: RouteResult, out_dir: Path, extra: dict | None = None) -> Path:
    path = Path(out_dir) / result.agent / f"{result.route}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({**result.to_dict(), **(extra or {})}, indent=2))
    return path


def benchmark_line(summary: dict) -> str:
    """Simulated seconds per wall second, and the wall time split into render, model and simulation."""
    t = summary["timing_s"]
    total = max(t["total"], 1e-9)
    ticks = max(summary.get("ticks", 0), 1)
    return (
        f"{summary['sim_s'] / total:.2f} simulated s per wall s ({summary['sim_s']:.0f} s in {total:.0f} s): "
        f"render {t['render']:.1f} s ({100 * t['render'] / total:.0f} %), model {t['model']:.1f} s "
        f"({100 * t['model'] / total:.0f} %, {1000 * t['model'] / ticks:.0f} ms per plan), simulation "
        f"{t['simulation']:.1f} s ({100 * t['simulation'] / total:.0f} %), animation {t['animation']:.1f} s"
    )


def table_head(head: str) -> list[str]:
    """A Markdown table's header line and its rule, as many columns as the header has."""
    return [head, "|" + "---|" * (head.count("|") - 1)]


def summary_table(summaries: dict, titles: dict | None = None) -> str:
    """Markdown: one row per agent (in the given order)."""
    titles = titles or {}
    head = (
        "| agent | DS | RC | RC in lanes | penalty | outside lanes | "
        + " | ".join(t for _, t in PER_KM)
        + " | completed / blocked / timeout / deviated | km | sim s | wall s |"
    )
    lines = table_head(head)
    for name, s in summaries.items():
        e = s["ends"]
        lines.append(
            f"| {titles.get(name, name)} | **{s['ds']:.1f}** | {s['rc']:.1f} | {s['rc_in_lanes']:.1f} | {s['penalty']:.2f} | "
            f"{100 * s['outside_share']:.1f} % | "
            + " | ".join(f"{s['per_km'][k]:.2f}" for k, _ in PER_KM)
            + f" | {e['completed']} / {e['blocked']} / {e['timeout']} / {e['route_deviation']} | {s['km']:.2f} | "
            f"{s['sim_s']:.0f} | {s['timing_s']['total']:.0f} |"
        )
    return "\n".join(lines)


def turn_table(summaries: dict, titles: dict | None = None) -> str:
    """Markdown: junction passages per agent and command, in lane / left the lane / collided / blocked
    (not reached: the route ended first), and the share of the reached passages driven in lane."""
    titles = titles or {}
    head = (
        "| agent | command | in lane | "
        + " | ".join(o.replace("_", " ") for o in OUTCOMES[1:])
        + " | success |"
    )
    lines = table_head(head)
    for name, s in summaries.items():
        for command, c in s["turns"].items():
            rate = "n/a" if not c["passages"] else f"{100 * c['success']:.0f} % of {c['passages']}"
            lines.append(
                f"| {titles.get(name, name)} | {command} | "
                + " | ".join(str(c[o]) for o in OUTCOMES)
                + f" | {rate} |"
            )
    return "\n".join(lines)


def per_route_table(results: dict) -> str:
    """Markdown: DS per route (rows) and agent (columns), with each agent's route end."""
    agents = list(results)
    routes = [r.route for r in results[agents[0]]]
    lines = ["| route | " + " | ".join(agents) + " |", "|---|" + "---|" * len(agents)]
    for i, route in enumerate(routes):
        cells = [f"{results[a][i].score['ds']:.0f} ({results[a][i].end})" for a in agents]
        lines.append(f"| {route} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write_summary(out_dir: Path, summaries: dict, results: dict, titles: dict, header: str) -> str:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    markdown = "\n\n".join(
        [
            header,
            summary_table(summaries, titles),
            "Junction passages, each scored on its own (uad.closed_loop.junctions)",
            turn_table(summaries, titles),
            "Per route: driving score (route end)",
            per_route_table(results),
            "Benchmark (wall time on this machine)",
            "\n".join(f"- {titles.get(n, n)}: {benchmark_line(s)}" for n, s in summaries.items()),
        ]
    )
    (out_dir / "summary.md").write_text(markdown + "\n")
    (out_dir / "summary.json").write_text(json.dumps(summaries, indent=2))
    return markdown
