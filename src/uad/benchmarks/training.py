"""Training throughput with the real DataModule: samples/s and the split of a step.

One step = data wait (next batch from the loader, moved to the device) -> forward (`model(batch)`
and `model.loss`, the direction-aware views included) -> backward -> optimiser (gradient clipping as
the trainer config asks, `optimizer.step`, `zero_grad`, the scheduler). This is the work of
`UADLitModule.training_step` without Lightning's logging, so the shares say where a step's time goes.
The loader is read epoch after epoch, so `warmup` may span a whole epoch and the timed steps then
show a later epoch's cost (rendered samples from the disk cache, trunk features from the trunk cache).
"""

from __future__ import annotations

import torch
from lightning.fabric.utilities.apply_func import move_data_to_device

from uad.benchmarks.inference import build_model
from uad.benchmarks.timing import Clock, PeakMemory, autocast, summarize
from uad.optim import param_groups

PHASES = ("data_wait", "forward", "backward", "optimizer")


def epochs(loader):
    """The loader's batches, one epoch after another (the sampler's epoch set as Lightning does)."""
    epoch = 0
    while True:
        if hasattr(loader.sampler, "set_epoch"):
            loader.sampler.set_epoch(epoch)
        yield from loader
        epoch += 1


def train_throughput(
    datamodule,
    model_cfg: dict,
    optimizer_fn,
    scheduler_fn,
    device: torch.device,
    steps: int,
    warmup: int,
    precision: str = "32-true",
    backbone_lr_mult: float = 0.1,
    gradient_clip_val: float | None = None,
) -> dict:
    if steps < 1 or warmup < 0:
        raise ValueError(f"iterations={steps} must be >= 1 and warmup={warmup} >= 0")
    datamodule.setup("fit")
    loader = datamodule.train_dataloader()
    with PeakMemory(device) as memory:
        model = build_model(model_cfg, device).train()
        lr = optimizer_fn.keywords.get("lr", 2e-4)
        optimizer = optimizer_fn(param_groups(model, lr, backbone_lr_mult))
        scheduler = scheduler_fn(optimizer, total_steps=steps + warmup) if scheduler_fn else None
        clock, times, samples = Clock(device), {p: [] for p in PHASES}, 0
        batches = epochs(loader)
        for it in range(warmup + steps):
            clock.mark()
            batch = move_data_to_device(next(batches), device)
            clock.mark()
            with autocast(device, precision):
                outputs = model(batch)
                total, _ = model.loss(batch, outputs)
            clock.mark()
            total.backward()
            clock.mark()
            if gradient_clip_val:
                torch.nn.utils.clip_grad_norm_(model.parameters(), gradient_clip_val)
            optimizer.step()
            optimizer.zero_grad(set_to_none=True)
            if scheduler is not None:
                scheduler.step()
            clock.mark()
            laps = clock.laps()
            if not torch.isfinite(total):
                raise FloatingPointError(f"non-finite training loss {float(total)} at benchmark step {it}")
            if it >= warmup:
                samples += batch["gt_traj"].shape[0]
                for phase, ms in zip(PHASES, laps):
                    times[phase].append(ms)
    step_ms = [sum(s) for s in zip(*times.values())]
    phases = {p: summarize(v) for p, v in times.items()}
    elapsed = sum(step_ms)
    for p, v in times.items():
        phases[p]["share"] = sum(v) / elapsed  # of the summed step time, so shares add up to 100 %
    return {
        "batch_size": datamodule.batch_size,
        "num_workers": datamodule.num_workers,
        "precision": precision,
        "steps": steps,
        "warmup": warmup,
        "samples_per_s": 1000.0 * samples / elapsed,
        "step": summarize(step_ms),
        "phases": phases,
        "iterations_ms": times,
        **memory.to_dict(),
    }
