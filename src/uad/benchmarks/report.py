"""Markdown tables for the benchmark modes (the JSON file holds the same numbers and more)."""

from __future__ import annotations

from uad.benchmarks.data import to_markdown
from uad.benchmarks.inference import STAGES

# The paper's A100 runtime table (UAD, ResNet-101, 1600x900, BEV 200x200): ms and share of total
PAPER_RUNTIME = {
    "Backbone": (36.0, 0.260),
    "BEV Encoder": (81.5, 0.589),
    "Angular Partition": (1.1, 0.008),
    "Dreaming Decoder": (18.2, 0.132),
    "Planning Head": (1.5, 0.011),
    "Total": (138.3, 1.0),
}
# The paper's FPS vs partition angle (UAD, ResNet-101, 1600x900, A100)
PAPER_FPS_BY_THETA = {1: 5.0, 2: 6.3, 4: 7.2, 8: 7.7, 15: 8.1, 30: 8.4}


def _ms(s: dict) -> str:
    return f"{s['median']:.1f} [{s['p25']:.1f}–{s['p75']:.1f}]"


def entry_title(entry: dict, name: str) -> str:
    h, w = entry["image_size"]
    return (
        f"{name}: image {w}x{h}, BEV {entry['bev_size']}x{entry['bev_size']}, theta {entry['theta']:g} "
        f"(K={entry['num_sectors']}, N={entry['max_cells']}), batch {entry['batch_size']}, "
        f"queue {entry['queue']}, {entry['precision']}, {entry['total']['n']} iterations"
    )


def latency_table(entry: dict, name: str) -> str:
    rows = [
        f"**{entry_title(entry, name)}**",
        "",
        "| Module | Latency (ms), median [IQR] | Proportion (%) | Paper A100 (ms) | Paper (%) |",
        "|---|---:|---:|---:|---:|",
    ]
    for stage in STAGES:
        m, (pms, pshare) = entry["modules"][stage], PAPER_RUNTIME[stage]
        rows.append(f"| {stage} | {_ms(m)} | {100 * m['share']:.1f} | {pms:.1f} | {100 * pshare:.1f} |")
    rows.append(f"| Total | {_ms(entry['total'])} | 100.0 | {PAPER_RUNTIME['Total'][0]:.1f} | 100.0 |")
    rows.append(f"| FPS | {entry['fps']:.2f} | | 7.2 | |")
    rows.append(f"| Peak memory (MB, {entry['memory_kind']}) | {entry['peak_memory_mb']:.0f} | | | |")
    return "\n".join(rows)


def scaling_table(entries: list[dict], key: str, title: str) -> str:
    """Each module's median and its growth over the first entry, one row per entry."""
    first = entries[0]
    cols = [*STAGES, "Total"]
    rows = [
        f"**{title}** (ms, and x growth over the first row)",
        "",
        f"| {key} | K x N | " + " | ".join(cols) + " | FPS | Paper FPS |",
        "|---|---|" + "---:|" * (len(cols) + 2),
    ]
    for e in entries:
        cells = []
        for c in cols:
            now = e["total"] if c == "Total" else e["modules"][c]
            base = first["total"] if c == "Total" else first["modules"][c]
            cells.append(f"{now['median']:.1f} (x{now['median'] / base['median']:.2f})")
        if key == "theta":
            label, paper = f"{e['theta']:g}°", PAPER_FPS_BY_THETA.get(int(e["theta"]))
        else:
            h, w = e["image_size"]
            label, paper = f"BEV {e['bev_size']}, image {w}x{h}", None
        paper_text = f"{paper:.1f}" if paper else "–"
        rows.append(
            f"| {label} | {e['num_sectors']} x {e['max_cells']} | "
            + " | ".join(cells)
            + f" | {e['fps']:.2f} | {paper_text} |"
        )
    return "\n".join(rows)


def train_table(result: dict, name: str) -> str:
    rows = [
        f"**{name}: training, batch {result['batch_size']}, {result['num_workers']} workers, "
        f"{result['precision']}, {result['steps']} steps after {result['warmup']} warm-up**",
        "",
        "| Phase | ms / step, median [IQR] | Share of step time (%) |",
        "|---|---:|---:|",
    ]
    for phase, s in result["phases"].items():
        rows.append(f"| {phase.replace('_', ' ')} | {_ms(s)} | {100 * s['share']:.1f} |")
    rows.append(f"| step | {_ms(result['step'])} | 100.0 |")
    rows.append(f"| samples/s | {result['samples_per_s']:.2f} | |")
    rows.append(f"| Peak memory (MB, {result['memory_kind']}) | {result['peak_memory_mb']:.0f} | |")
    if result.get("trunk_cache"):
        c = result["trunk_cache"]
        rows.append(
            f"| Trunk cache (images served / computed, warm-up included) | {c['hits']} / {c['misses']} | |"
        )
    if result.get("modules"):
        rows += ["", "| Forward, by part (inclusive) | ms / step, median [IQR] | Share of step time (%) |"]
        rows.append("|---|---:|---:|")
        for part, s in result["modules"].items():
            rows.append(f"| {part} | {_ms(s)} | {100 * s['share']:.1f} |")
    return "\n".join(rows)


def data_table(rows: list[dict], name: str) -> str:
    """The data benchmark's own table (uad.benchmarks.data.to_markdown) under a title."""
    title = f"**{name}: DataModule train loader, batch {rows[0]['batch_size']}**"
    return f"{title}\n\n{to_markdown(rows)}"
