"""`scripts/benchmark.py` body: one mode per call, a Markdown table on stdout and a JSON file.

    python scripts/benchmark.py mode=latency model=uad_tiny iterations=3 warmup=1
    python scripts/benchmark.py mode=scaling model=uad_tiny sizes=[]
    python scripts/benchmark.py mode=train experiment=synthetic iterations=24
    python scripts/benchmark.py mode=data workers=[0,2]
    python scripts/benchmark.py mode=detector pseudo_labels.arch=swin-t iterations=2

`run(cfg)` takes the composed config (conf/benchmark.yaml) and returns the JSON-ready result, so
tests call it in-process.
"""

from __future__ import annotations

import json
from pathlib import Path

import torch
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from uad.benchmarks import report
from uad.benchmarks.data import time_loader
from uad.benchmarks.detector import detector_table, detector_throughput
from uad.benchmarks.inference import latency_entries
from uad.benchmarks.machine import header, machine_info
from uad.benchmarks.timing import resolve_device
from uad.benchmarks.training import train_throughput
from uad.data.rig import load_rig

MODES = ("latency", "scaling", "train", "data", "detector")
# the stages that depend on theta (backbone and BEV encoder do not)
THETA_STAGES = ("Angular Partition", "Dreaming Decoder", "Planning Head")


def run_name(cfg: DictConfig) -> str:
    if cfg.get("name"):
        return str(cfg.name)
    try:
        from hydra.core.hydra_config import HydraConfig

        choices = HydraConfig.get().runtime.choices
        return str(choices.get("experiment") or choices.get("model"))
    except ValueError:  # composed without Hydra's runtime (tests)
        return cfg.model.backbone.name


def _latency(cfg, model_cfg, device, changes: list[dict]) -> list[dict]:
    """One entry per change of the model config, measured round-robin."""
    return latency_entries(
        [{**model_cfg, **c} for c in changes],
        device,
        cfg.iterations,
        cfg.warmup,
        batch_size=cfg.batch_size,
        queue=cfg.queue,
        precision=str(cfg.precision),
        cameras=load_rig(OmegaConf.select(cfg, "data.dataset.rig", default="nuscenes")).names,
    )


def run_latency(cfg, model_cfg, device, name) -> tuple[dict, str]:
    (entry,) = _latency(cfg, model_cfg, device, [{}])
    return {"entries": [entry]}, report.latency_table(entry, name)


def run_scaling(cfg, model_cfg, device, name) -> tuple[dict, str]:
    result, tables = {}, []
    thetas = [float(t) for t in cfg.thetas]
    if thetas:
        entries = _latency(cfg, model_cfg, device, [{"theta": t} for t in thetas])
        ratio = entries[0]["total"]["median"] / entries[-1]["total"]["median"]
        head = [sum(e["modules"][s]["median"] for s in THETA_STAGES) for e in entries]
        result["thetas"] = entries
        result["total_ratio_first_last_theta"] = ratio
        result["head_ratio_first_last_theta"] = head[0] / head[-1]
        tables.append(report.scaling_table(entries, "theta", f"{name}: cost vs partition angle"))
        tables.append(
            f"total latency theta={thetas[0]:g} / theta={thetas[-1]:g}: {ratio:.3f} "
            f"(paper, FPS 8.4 / 5.0 for 30 / 1 deg: 1.680); the theta-dependent stages alone "
            f"({' + '.join(THETA_STAGES)}): {head[0]:.1f} / {head[-1]:.1f} ms = {head[0] / head[-1]:.3f}"
        )
    sizes = [OmegaConf.to_container(s) if OmegaConf.is_config(s) else s for s in cfg.sizes]
    if sizes:
        for s in sizes:
            if set(s) != {"bev_size", "image_size"}:
                raise ValueError(f"sizes: each entry needs exactly bev_size and image_size, got {s}")
        entries = _latency(cfg, model_cfg, device, sizes)
        result["sizes"] = entries
        tables.append(report.scaling_table(entries, "size", f"{name}: cost vs BEV / image size"))
    if not tables:
        raise ValueError("mode=scaling needs a non-empty `thetas` or `sizes` list")
    return result, "\n\n".join(tables)


def run_train(cfg, model_cfg, device, name) -> tuple[dict, str]:
    datamodule = instantiate(cfg.data)
    result = train_throughput(
        datamodule,
        model_cfg,
        instantiate(cfg.optimizer),
        instantiate(cfg.scheduler) if cfg.get("scheduler") else None,
        device,
        cfg.iterations,
        cfg.warmup,
        precision=str(cfg.precision),
        backbone_lr_mult=cfg.backbone_lr_mult,
        gradient_clip_val=cfg.trainer.get("gradient_clip_val"),
    )
    return result, report.train_table(result, name)


def run_data(cfg, model_cfg, device, name) -> tuple[dict, str]:
    rows = []
    for scenes in cfg.scenes:
        if scenes not in ("cold", "warm"):
            raise ValueError(f"scenes: {scenes!r} must be cold or warm")
        for workers in cfg.workers:
            datamodule = instantiate(cfg.data, num_workers=int(workers))
            timed = time_loader(datamodule, cfg.iterations, cfg.warmup, warm=scenes == "warm")
            rows.append(
                {"mode": scenes, "workers": int(workers), "batch_size": datamodule.batch_size, **timed}
            )
    return {"rows": rows}, report.data_table(rows, name)


def run_detector(cfg, model_cfg, device, name) -> tuple[dict, str]:
    result = detector_throughput(cfg.pseudo_labels, device, cfg.iterations, cfg.warmup)
    return result, detector_table(result, name)


RUNNERS = {
    "latency": run_latency,
    "scaling": run_scaling,
    "train": run_train,
    "data": run_data,
    "detector": run_detector,
}


def run(cfg: DictConfig) -> dict:
    if cfg.mode not in RUNNERS:
        raise ValueError(f"mode={cfg.mode!r} must be one of {MODES}")
    if cfg.get("threads"):
        torch.set_num_threads(int(cfg.threads))
    device = resolve_device(str(cfg.device))
    model_cfg = OmegaConf.to_container(cfg.model, resolve=True)
    name = run_name(cfg)
    machine = machine_info(device)
    result, table = RUNNERS[cfg.mode](cfg, model_cfg, device, name)
    out = {"mode": cfg.mode, "name": name, "machine": machine, "model": model_cfg, **result}
    print(f"{header(machine)}\n\n{table}\n")
    if cfg.get("out"):
        path = Path(cfg.out)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(out, indent=1))
        print(f"wrote {path}")
    return out
