"""Training throughput with the real DataModule: samples/s and the split of a step.

One step = data wait (next batch from the loader, moved to the device) -> forward (`model(batch)`
and `model.loss`, the direction-aware views included) -> backward -> optimiser (gradient clipping as
the trainer config asks, `optimizer.step`, `zero_grad`, the scheduler). This is the work of
`UADLitModule.training_step` without Lightning's logging, so the shares say where a step's time goes.
`modules` is the forward phase split by the model's parts (inclusive forward time per step:
the trunk inside the backbone, the head's parts over every direction-aware view).
Every train scene is simulated before the loader starts (`planning_inputs`, as a run with a
plan prior does at its start), so the steps show a run's steady state, not its first visit of each
scene in every worker. The loader is read epoch after epoch, so `warmup` may span a whole epoch and the timed steps then
show a later epoch's cost (rendered samples from the disk cache, trunk features from the trunk cache).
"""

from __future__ import annotations

import torch
from lightning.fabric.utilities.apply_func import move_data_to_device

from uad.benchmarks.inference import build_model
from uad.benchmarks.timing import Clock, ModuleClock, PeakMemory, autocast, summarize
from uad.optim import param_groups

PHASES = ("data_wait", "forward", "backward", "optimizer")
# the model's parts whose forward time a step reports: name -> attribute path on the UAD model
MODEL_PARTS = {
    "backbone": "backbone",
    "trunk (in backbone)": "backbone.body",
    "bev_encoder": "bev_encoder",
    "angular": "angular",
    "decoder": "decoder",
    "planner": "planner",
}


def model_parts(model) -> dict:
    """{name: module} of `MODEL_PARTS` the model has."""
    parts = {}
    for name, path in MODEL_PARTS.items():
        module = model
        for attr in path.split("."):
            module = getattr(module, attr, None)
        if module is not None:
            parts[name] = module
    return parts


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
    train = datamodule.dataset("train")
    if hasattr(train, "planning_inputs"):
        # every train scene simulated here before the loader's workers fork, as `train.py` does when it
        # fits a plan prior or baseline on them: the workers inherit the scenes instead of simulating
        # each one again inside the timed steps
        train.planning_inputs()
    loader = datamodule.train_dataloader()
    with PeakMemory(device) as memory:
        model = build_model(model_cfg, device).train()
        lr = optimizer_fn.keywords.get("lr", 2e-4)
        optimizer = optimizer_fn(param_groups(model, lr, backbone_lr_mult))
        scheduler = scheduler_fn(optimizer, total_steps=steps + warmup) if scheduler_fn else None
        clock, times, samples = Clock(device), {p: [] for p in PHASES}, 0
        module_clock = ModuleClock(model_parts(model)) if device.type == "cpu" else None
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
            if module_clock is not None:
                module_clock.end_step(keep=it >= warmup)
            if it >= warmup:
                samples += batch["gt_traj"].shape[0]
                for phase, ms in zip(PHASES, laps):
                    times[phase].append(ms)
    if module_clock is not None:
        module_clock.close()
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
        "modules": {} if module_clock is None else _module_summary(module_clock.steps, step_ms),
        "trunk_cache": _trunk_cache_counts(model),
        "iterations_ms": times,
        **memory.to_dict(),
    }


def _module_summary(steps: dict, step_ms: list) -> dict:
    """Each part's per-step forward ms and its share of the whole step."""
    elapsed = max(sum(step_ms), 1e-9)
    return {name: {**summarize(ms), "share": sum(ms) / elapsed} for name, ms in steps.items()}


def _trunk_cache_counts(model) -> dict | None:
    """Images the frozen trunk's feature cache served and computed over the run (warm-up included)."""
    cache = getattr(getattr(model, "backbone", None), "trunk_cache", None)
    return None if cache is None else {"hits": cache.hits, "misses": cache.misses}
