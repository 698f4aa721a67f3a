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
import time
from pathlib import Path

import torch
from omegaconf import OmegaConf

from uad.model import UAD
from uad.model.example_batch import example_batch

CONF_DIR = Path(__file__).resolve().parents[3] / "conf" / "model"
STAGES = ("Backbone", "BEV Encoder", "Angular Partition", "Dreaming Decoder", "Planning Head")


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


@torch.no_grad()
def measure(model: UAD, batch: dict, iters: int = 5, warmup: int = 1) -> dict[str, list[float]]:
    """Milliseconds per stage and iteration, stages run in the order `forward` runs them."""
    device = next(model.parameters()).device
    sync = torch.cuda.synchronize if device.type == "cuda" else (lambda: None)
    images, l2i, ego = batch["images"], batch["lidar2img"], batch["ego_motion"]
    hw = tuple(images.shape[-2:])
    times = {s: [] for s in STAGES}
    for it in range(warmup + iters):
        stamps = []
        sync()
        stamps.append(time.perf_counter())
        feats = model.encode_images(images)
        sync()
        stamps.append(time.perf_counter())
        bev = model.encode_bev(feats, l2i, ego, hw)
        sync()
        stamps.append(time.perf_counter())
        part = model.partition(bev)
        sync()
        stamps.append(time.perf_counter())
        dec = model.decode(part)
        sync()
        stamps.append(time.perf_counter())
        model.plan(dec["queries"], batch["command"], batch["ego_status"])
        sync()
        stamps.append(time.perf_counter())
        if it >= warmup:
            for s, a, b in zip(STAGES, stamps, stamps[1:]):
                times[s].append(1000.0 * (b - a))
    return times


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
