"""Data benchmark: samples/s of the DataModule at the default synthetic config, and where time goes.

    python -m uad.benchmarks.data [--workers 0 2] [--batches 8] [--warmup 1] [--modes cold warm] [overrides ...]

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

from hydra import compose, initialize_config_dir
from hydra.utils import instantiate

CONF_DIR = Path(__file__).resolve().parents[3] / "conf"


def load_datamodule(num_workers: int = 0, labeler=None, overrides=(), conf_dir=CONF_DIR):
    """The data config as a run composes it (conf/preview.yaml: data=synthetic + the model's image
    size), with `num_workers` set and the labeler given here instead of the `labels` node."""
    with initialize_config_dir(config_dir=str(conf_dir), version_base="1.3"):
        cfg = compose("preview", overrides=[*overrides, f"data.num_workers={num_workers}"])
    return instantiate(cfg.data, labeler=labeler)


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
    start, cpu, samples = time.perf_counter(), time.process_time(), 0
    for _ in range(batches):
        samples += len(next(loader)["meta"])
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    spent = {k: dataset.timings[k] - before[k] for k in before}
    return {
        "samples_per_s": samples / elapsed,
        "ms_per_sample": 1e3 * elapsed / samples,
        "cpu_ms_per_sample": 1e3 * cpu / samples,  # this process only: the whole cost with 0 workers
        "spent": spent,
    }


def benchmark_data(
    workers=(0, 2),
    batches: int = 8,
    warmup: int = 1,
    overrides=(),
    labeler=None,
    modes=("cold", "warm"),
) -> list[dict]:
    rows = []
    for mode in modes:
        for w in workers:
            result = time_loader(load_datamodule(w, labeler, overrides), batches, warmup, warm=mode == "warm")
            rows.append({"mode": mode, "workers": w, **result})
    return rows


def to_markdown(rows: list[dict]) -> str:
    """One row per (scenes cold/warm, workers); CPU ms and the time split only where the work ran
    in this process (0 workers)."""
    lines = [
        "| scenes | workers | samples/s | wall ms/sample | CPU ms/sample | render | simulate | targets | labels |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        spent, total = r["spent"], max(r["spent"]["total"], 1e-9)
        if spent["samples"]:
            cells = [f"{r['cpu_ms_per_sample']:.0f}"]
            cells += [f"{100 * spent[k] / total:.0f} %" for k in ("render", "simulate", "targets", "labels")]
        else:  # the work ran in worker processes
            cells = ["(in workers)"] * 5
        head = f"| {r['mode']} | {r['workers']} | {r['samples_per_s']:.2f} | {r['ms_per_sample']:.0f} | "
        lines.append(head + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description="samples/s of the synthetic DataModule")
    parser.add_argument("--workers", type=int, nargs="+", default=[0, 2])
    parser.add_argument("--batches", type=int, default=8)
    parser.add_argument("--warmup", type=int, default=1)
    parser.add_argument("overrides", nargs="*", help="Hydra overrides, e.g. data.dataset.image_size=[64,112]")
    parser.add_argument("--modes", nargs="+", default=["cold", "warm"], choices=["cold", "warm"])
    args = parser.parse_args(argv)
    rows = benchmark_data(args.workers, args.batches, args.warmup, args.overrides, modes=args.modes)
    print(to_markdown(rows))


if __name__ == "__main__":
    main()
