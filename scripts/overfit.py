"""Overfitting check of the CPU model: 8 fixed batches, a few hundred AdamW steps, the loss curve.

    .venv/bin/python scripts/overfit.py [--source synthetic|random] [--steps 300] [--model uad_synthetic]

Pass criterion (issue #4): L_imi falls by at least 5x and L_spat ends below 0.2. Values are averaged
over one pass through the 8 batches (the first 8 steps vs the last 8). With `--source synthetic` the
batches come from the synthetic town with simulated-detector labels; `random` uses
`uad.model.example_batch` (noise images, random boxes), which needs no other package part.
"""

from __future__ import annotations

import argparse
import statistics
import sys

import torch

from uad.benchmarks.latency import load_config
from uad.data.batch import collate
from uad.model import TERMS, UAD
from uad.model.example_batch import example_batch


def synthetic_batches(d: dict, count: int, batch_size: int, queue: int) -> list[dict]:
    from uad.data.synthetic.dataset import SyntheticTownDataset
    from uad.labels import PretextLabeler
    from uad.labels.simulated import SimulatedDetector

    labeler = PretextLabeler(SimulatedDetector(), bev_size=d["bev_size"], half_range=d["half_range"])
    data = SyntheticTownDataset(
        split="train", labeler=labeler, image_size=d["image_size"], queue_length=queue
    )
    step = max(1, len(data) // (count * batch_size))
    idx = [i * step for i in range(count * batch_size)]
    return [collate([data[j] for j in idx[b : b + batch_size]]) for b in range(0, len(idx), batch_size)]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", default="uad_synthetic")
    p.add_argument("--source", choices=["synthetic", "random"], default="synthetic")
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--batch-size", type=int, default=2)
    p.add_argument("--queue", type=int, default=1)
    p.add_argument("--lr", type=float, default=5e-4)
    p.add_argument("--every", type=int, default=25)
    p.add_argument("--set", nargs="*", default=[], help="model config overrides")
    args = p.parse_args(argv)
    d = load_config(args.model, args.set)
    torch.manual_seed(0)
    if args.source == "synthetic":
        batches = synthetic_batches(d, 8, args.batch_size, args.queue)
    else:
        hw = tuple(d["image_size"])
        batches = [
            example_batch(args.batch_size, args.queue, hw, d["bev_size"], d["half_range"], seed=s)
            for s in range(8)
        ]
    model = UAD.from_dict(d).train()
    opt = torch.optim.AdamW([q for q in model.parameters() if q.requires_grad], lr=args.lr, weight_decay=0.01)
    history = []
    for step in range(args.steps):
        batch = batches[step % len(batches)]
        total, terms = model.loss(batch, model(batch))
        opt.zero_grad(set_to_none=True)
        total.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 35.0)  # UniAD's clip
        opt.step()
        history.append({"total": float(total.detach()), **{k: float(v) for k, v in terms.items()}})
        if (step + 1) % args.every == 0 or step == 0:
            recent = history[-len(batches) :]
            avg = {k: statistics.mean(h[k] for h in recent) for k in ("total", *TERMS)}
            print(f"step {step + 1:4d}  " + "  ".join(f"{k} {v:.4f}" for k, v in avg.items()), flush=True)
    first = {k: statistics.mean(h[k] for h in history[: len(batches)]) for k in TERMS}
    last = {k: statistics.mean(h[k] for h in history[-len(batches) :]) for k in TERMS}
    ratio = first["imi"] / max(last["imi"], 1e-12)
    ok = ratio >= 5.0 and last["spat"] < 0.2
    print(
        f"L_imi {first['imi']:.4f} -> {last['imi']:.4f} ({ratio:.1f}x), L_spat {first['spat']:.4f} -> {last['spat']:.4f}"
    )
    print("PASS" if ok else "FAIL", "(criterion: L_imi down >= 5x and L_spat < 0.2)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
