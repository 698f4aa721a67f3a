"""Per-module inference latency of UAD in the paper's runtime layout, for one model config.

Stages are the model's own stage methods in the order `forward` runs them (DESIGN.md §6):
backbone (`encode_images`), BEV encoder, angular partition (gather + angular perception),
dreaming decoder, planning head (with the plan prior and the route's target point where the config
has them, as `forward` runs it). Random weights (`pretrained: none`, an unfitted prior's net as it is
built): latency does not depend on them and nothing is downloaded. Eval mode, no_grad, the example
ring rig at the config's sizes.
"""

from __future__ import annotations

import torch

from uad.benchmarks.timing import Clock, PeakMemory, autocast, summarize
from uad.data.batch import CAMERA_NAMES
from uad.model import UAD
from uad.model.example_batch import example_batch

STAGES = ("Backbone", "BEV Encoder", "Angular Partition", "Dreaming Decoder", "Planning Head")
DEFAULT_IMAGE_SIZE = (128, 224)  # for a model config with image_size: null


def build_model(model_cfg: dict, device: torch.device) -> UAD:
    """UAD with random weights from a plain model config dict (a copy is changed, not the input)."""
    d = {**model_cfg, "backbone": {**model_cfg["backbone"], "pretrained": "none", "checkpoint": None}}
    torch.manual_seed(0)
    model = UAD.from_dict(d).to(device).eval()
    if model.plan_prior is not None:
        model.plan_prior.fitted.fill_(True)  # its net as built: timed, never trusted
    return model


def model_batch(model: UAD, batch_size: int, queue: int, device: torch.device, cameras=CAMERA_NAMES) -> dict:
    cfg = model.config
    hw = tuple(cfg.image_size or DEFAULT_IMAGE_SIZE)
    batch = example_batch(batch_size, queue, hw, cfg.bev_size, cfg.half_range, cameras=cameras)
    if cfg.use_target_point:
        batch["target_point"] = batch["gt_traj"][:, -1]  # (B, 2): a point ahead on the path
    return {k: v.to(device) if torch.is_tensor(v) else v for k, v in batch.items()}


@torch.no_grad()
def measure_stages(
    model: UAD, batch: dict, iterations: int, warmup: int, precision: str = "32-true"
) -> dict[str, list[float]]:
    """Milliseconds per stage and timed iteration (the `warmup` first iterations are dropped)."""
    if iterations < 1 or warmup < 0:
        raise ValueError(f"iterations={iterations} must be >= 1 and warmup={warmup} >= 0")
    device = next(model.parameters()).device
    clock = Clock(device)
    images, l2i, ego = batch["images"], batch["lidar2img"], batch["ego_motion"]
    hw = tuple(images.shape[-2:])
    times = {s: [] for s in STAGES}
    for it in range(warmup + iterations):
        with autocast(device, precision):
            clock.mark()
            feats = model.encode_images(images)
            clock.mark()
            bev = model.encode_bev(feats, l2i, ego, hw, batch.get("ego_status"))
            clock.mark()
            part = model.partition(bev)
            clock.mark()
            dec = model.decode(part)
            clock.mark()
            prior = None if model.plan_prior is None else model.plan_prior(batch)
            model.plan(
                dec["queries"], batch["command"], batch.get("ego_status"), prior=prior,
                target_point=batch.get("target_point"), bev=bev,
            )  # fmt: skip
            clock.mark()
        laps = clock.laps()
        if it >= warmup:
            for stage, ms in zip(STAGES, laps):
                times[stage].append(ms)
    return times


def latency_entries(
    model_cfgs: list[dict],
    device: torch.device,
    iterations: int,
    warmup: int,
    batch_size: int = 1,
    queue: int = 1,
    precision: str = "32-true",
    cameras=CAMERA_NAMES,
) -> list[dict]:
    """Row groups of the runtime table, one per config, measured round-robin (`cameras`: the rig's
    names, which set N of the batch): iteration i of every
    config runs before iteration i + 1 of any, so a change of machine load hits all entries alike
    (the growth ratios of a sweep stay meaningful on a shared machine). All models stay resident, so
    each peak memory includes the other entries' weights."""
    if iterations < 1 or warmup < 0:
        raise ValueError(f"iterations={iterations} must be >= 1 and warmup={warmup} >= 0")
    models = [build_model(cfg, device) for cfg in model_cfgs]
    batches = [model_batch(m, batch_size, queue, device, cameras) for m in models]
    times = [{s: [] for s in STAGES} for _ in models]
    peaks = [None] * len(models)
    for it in range(warmup + iterations):
        for k, (model, batch) in enumerate(zip(models, batches)):
            with PeakMemory(device) as memory:
                step = measure_stages(model, batch, 1, 0, precision)
            if it >= warmup:
                for stage, ms in step.items():
                    times[k][stage].extend(ms)
                peaks[k] = memory.to_dict() if peaks[k] is None else max(peaks[k], memory.to_dict(), key=_mb)
    return [
        {**_entry(model, t, peak, batch_size, queue, precision), "cameras": len(cameras)}
        for model, t, peak in zip(models, times, peaks)
    ]


def _mb(memory: dict) -> float:
    return memory["peak_memory_mb"] or 0.0


def _entry(model: UAD, times: dict, memory: dict, batch_size: int, queue: int, precision: str) -> dict:
    """Per-module summaries, shares, total, FPS and peak memory of one config."""
    modules = {s: summarize(v) for s, v in times.items()}
    # shares of the summed module medians, so that they add up to 100 %
    denom = sum(m["median"] for m in modules.values())
    for m in modules.values():
        m["share"] = m["median"] / denom
    total = summarize([sum(step) for step in zip(*times.values())])
    cfg = model.config
    return {
        "theta": cfg.theta,
        "bev_size": cfg.bev_size,
        "image_size": list(cfg.image_size or DEFAULT_IMAGE_SIZE),
        "num_sectors": model.sectors.num_tokens,
        "max_cells": model.sectors.max_cells,
        "batch_size": batch_size,
        "queue": queue,
        "precision": precision,
        "modules": modules,
        "total": total,
        "fps": 1000.0 * batch_size / total["median"],
        "iterations_ms": times,
        **memory,
    }
