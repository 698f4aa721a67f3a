"""Module latency of UAD in the layout of the paper's runtime table (appendix, Tab. module runtime).

    python -m uad.benchmarks.latency --model uad_tiny [--iters 5] [--warmup 1] [--queue 1] [--threads N]
        [--device cpu|cuda] [--set encoder.layers=6 ...]

The model config is conf/model/<model>.yaml (OmegaConf.load, overrides from --set), with random weights
(`pretrained: none`: latency does not depend on them). Batch 1, inference (eval, no_grad), the example
ring rig at the config's image size. Queue 1 by default: online inference caches the previous BEV, so
one frame is encoded per step (the temporal attention costs the same either way).
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path

import torch
from omegaconf import OmegaConf

from uad.benchmarks.inference import STAGES, measure_stages  # noqa: F401 (STAGES re-exported)
from uad.model import UAD
from uad.model.example_batch import example_batch

CONF_DIR = Path(__file__).resolve().parents[3] / "conf" / "model"


def load_config(name: str, overrides: list[str] = (), conf_dir: Path = CONF_DIR) -> dict:
    path = conf_dir / f"{name}.yaml"
    if not path.is_file():
        raise FileNotFoundError(
            f"model config {path} not found (choices: {sorted(p.stem for p in conf_dir.glob('*.yaml'))})"
        )
    cfg = OmegaConf.merge(OmegaConf.load(path), OmegaConf.from_dotlist(list(overrides)))
    d = OmegaConf.to_container(cfg, resolve=True)
    d["backbone"]["pretrained"] = "none"
    d["backbone"]["checkpoint"] = None
    return d


def measure(model: UAD, batch: dict, iters: int = 5, warmup: int = 1) -> dict[str, list[float]]:
    """Milliseconds per stage and iteration, stages run in the order `forward` runs them
    (`uad.benchmarks.inference.measure_stages`: perf_counter on the CPU, CUDA events on a GPU)."""
    return measure_stages(model, batch, iters, warmup)


def table(times: dict[str, list[float]], title: str) -> str:
    totals = [sum(v) for v in zip(*times.values())]
    total = statistics.mean(totals)
    rows = [f"**{title}**", "", "| Module | Latency (ms) | Proportion (%) |", "|---|---:|---:|"]
    for stage, values in times.items():
        mean = statistics.mean(values)
        sd = statistics.stdev(values) if len(values) > 1 else 0.0
        rows.append(f"| {stage} | {mean:.1f} ± {sd:.1f} | {100 * mean / total:.1f} |")
    sd = statistics.stdev(totals) if len(totals) > 1 else 0.0
    rows.append(f"| Total | {total:.1f} ± {sd:.1f} | 100.0 |")
    rows.append(f"| FPS | {1000.0 / total:.2f} | |")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> str:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--model", default="uad_tiny", help="conf/model/<name>.yaml")
    parser.add_argument("--iters", type=int, default=5)
    parser.add_argument("--warmup", type=int, default=1)
    parser.add_argument("--queue", type=int, default=1)
    parser.add_argument("--threads", type=int, default=0, help="torch threads (0 = torch default)")
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--set", nargs="*", default=[], help="config overrides, e.g. decoder.window=-1")
    args = parser.parse_args(argv)
    if args.threads:
        torch.set_num_threads(args.threads)
    d = load_config(args.model, args.set)
    torch.manual_seed(0)
    model = UAD.from_dict(d).eval().to(args.device)
    batch = example_batch(1, args.queue, tuple(d["image_size"] or (128, 224)), d["bev_size"], d["half_range"])
    batch = {k: v.to(args.device) if torch.is_tensor(v) else v for k, v in batch.items()}
    times = measure(model, batch, args.iters, args.warmup)
    title = (
        f"{args.model} on {args.device} ({torch.get_num_threads()} threads), batch 1, queue {args.queue}, "
        f"image {d['image_size']}, BEV {d['bev_size']}x{d['bev_size']}, theta {d['theta']}, {args.iters} iters"
    )
    out = table(times, title)
    print(out)
    return out


if __name__ == "__main__":
    main()
