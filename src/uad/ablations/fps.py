"""FPS of a row's model, measured here rather than in training (training does not time inference).

Each finished job's `config_resolved.yaml` is rebuilt with random weights (speed does not depend on
them) and timed with `uad.benchmarks.latency.measure` at batch 1, one frame per step (online inference
caches the previous BEV), on the example rig at the job's image size; all rows of a table are timed on
one machine. Seeds share the model, so a row is timed once.
"""

from __future__ import annotations

from uad.ablations.jobs import Job, finished


def measure_fps(job: Job, device: str, iters: int) -> float:
    """Inference FPS of the job's model config: random weights, batch 1, one frame, example rig."""
    import torch
    from omegaconf import OmegaConf

    from uad.benchmarks.latency import measure
    from uad.model import UAD
    from uad.model.example_batch import example_batch

    config = job.path / "config_resolved.yaml"
    cfg = OmegaConf.to_container(OmegaConf.load(config).model, resolve=True)
    cfg["backbone"].update(pretrained="none", checkpoint=None)  # timing does not depend on the weights
    if device == "auto":
        device = "cuda" if torch.cuda.is_available() else "cpu"
    torch.manual_seed(0)
    model = UAD.from_dict(cfg).eval().to(device)
    size = tuple(cfg["image_size"] or (128, 224))
    batch = example_batch(1, 1, size, cfg["bev_size"], cfg["half_range"])
    batch = {k: v.to(device) if torch.is_tensor(v) else v for k, v in batch.items()}
    times = measure(model, batch, iters=iters, warmup=1)
    total_ms = sum(sum(v) for v in times.values()) / iters
    return 1000.0 / total_ms


def table_fps(jobs: dict[str, list[Job]], device: str, iters: int) -> dict[str, str]:
    """{row key: FPS cell} for the rows with a finished job."""
    out = {}
    for key, row_jobs in jobs.items():
        done = finished(row_jobs)
        if done:
            out[key] = f"{measure_fps(done[0], device, iters):.1f}"
    return out
