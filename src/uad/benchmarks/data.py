"""Data benchmark: samples/s of the DataModule at the default synthetic config, and where time goes.

    python -m uad.benchmarks.data [--workers 0 2] [--batches 8] [--warmup 1] [--config conf/data/synthetic.yaml]

For each worker count the train loader is iterated for `warmup` batches (workers start) and then
timed for `batches` batches, twice: `cold` = fresh processes that still simulate every scene they meet
(the first epoch), `warm` = every train scene simulated beforehand in this process (forked workers
inherit them), which is the steady state of persistent workers after the first epoch. The time split
(simulate / render / targets / labels) is measured inside the dataset of the 0-worker runs, where it
runs in this process.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from hydra.utils import instantiate
from omegaconf import OmegaConf

DEFAULT_CONFIG = Path(__file__).resolve().parents[3] / "conf" / "data" / "synthetic.yaml"


def load_datamodule(config: str | Path = DEFAULT_CONFIG, num_workers: int = 0, labeler=None, **overrides):
    """The data config as the training run would build it; `labels` is not resolved here (labeler given)."""
    cfg = OmegaConf.load(config)
    cfg.labeler = None
    for key, value in overrides.items():
        OmegaConf.update(cfg, key, value)
    cfg.num_workers = num_workers
    datamodule = instantiate(cfg)
    datamodule.labeler = labeler
    return datamodule


def time_loader(datamodule, batches: int, warmup: int, warm: bool = False) -> dict:
    datamodule.setup("fit")
    if warm:
        dataset = datamodule.dataset("train")
        for scene in range(dataset.num_scenes):
            dataset.scene(scene)
    loader = iter(datamodule.train_dataloader())
    for _ in range(warmup):
        next(loader)
    dataset = datamodule.dataset("train")
    before = dict(dataset.timings)
    start, samples = time.perf_counter(), 0
    for _ in range(batches):
        samples += len(next(loader)["meta"])
    elapsed = time.perf_counter() - start
    spent = {k: dataset.timings[k] - before[k] for k in before}
    return {"samples_per_s": samples / elapsed, "ms_per_sample": 1e3 * elapsed / samples, "spent": spent}


def benchmark_data(
    workers=(0, 2),
    batches: int = 8,
    warmup: int = 1,
    config=DEFAULT_CONFIG,
    labeler=None,
    modes=("cold", "warm"),
) -> list[dict]:
    rows = []
    for mode in modes:
        for w in workers:
            result = time_loader(load_datamodule(config, w, labeler), batches, warmup, warm=mode == "warm")
            rows.append({"mode": mode, "workers": w, **result})
    return rows


def to_markdown(rows: list[dict]) -> str:
    lines = [
        "| scenes | workers | samples/s | ms/sample | render | simulate | targets | labels |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        spent, total = r["spent"], max(r["spent"]["total"], 1e-9)
        if spent["samples"]:
            shares = [f"{100 * spent[k] / total:.0f} %" for k in ("render", "simulate", "targets", "labels")]
        else:  # the work ran in worker processes
            shares = ["(in workers)"] * 4
        lines.append(
            f"| {r['workers']} | {r['samples_per_s']:.2f} | {r['ms_per_sample']:.0f} | "
            + " | ".join(shares)
            + " |"
        )
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description="samples/s of the synthetic DataModule")
    parser.add_argument("--workers", type=int, nargs="+", default=[0, 2])
    parser.add_argument("--batches", type=int, default=8)
    parser.add_argument("--warmup", type=int, default=1)
    parser.add_argument("--config", default=str(DEFAULT_CONFIG))
    parser.add_argument("--modes", nargs="+", default=["cold", "warm"], choices=["cold", "warm"])
    args = parser.parse_args(argv)
    rows = benchmark_data(args.workers, args.batches, args.warmup, args.config, modes=args.modes)
    print(to_markdown(rows))


if __name__ == "__main__":
    main()
