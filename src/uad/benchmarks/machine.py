"""The machine a benchmark ran on, for the header of every table and the JSON file."""

from __future__ import annotations

import os
import platform
from pathlib import Path

import torch


def cpu_model(cpuinfo: str | None = None) -> str:
    """The CPU's model name and, where /proc/cpuinfo gives them, its family, model and stepping.

    Why the numbers: virtual machines may show one anonymised name ("AMD EPYC") for several CPU
    generations, and a seeded fit in one thread already differs between them (the target-point prior
    of `experiment=driving_target` at one commit and seed: val L2 0.833 m on one such host, 0.837 m
    on another), so runs that name only the model would pass for twins."""
    try:
        text = cpuinfo if cpuinfo is not None else Path("/proc/cpuinfo").read_text()
    except OSError:
        text = ""
    fields = {}
    for line in text.splitlines():
        key, _, value = line.partition(":")
        fields.setdefault(key.strip(), value.strip())  # the first processor's
    name = fields.get("model name") or platform.processor() or platform.machine()
    numbers = [f"{k} {fields[k]}" for k in ("cpu family", "model", "stepping") if fields.get(k)]
    return f"{name} ({', '.join(numbers)})" if numbers else name


def machine_info(device: torch.device) -> dict:
    """CPU model and cores, GPU name, torch version and threads, and the load when the run started
    (the CPU numbers of a shared machine mean little without it)."""
    info = {
        "cpu": cpu_model(),
        "cpu_cores": os.cpu_count(),
        "torch": torch.__version__,
        "threads": torch.get_num_threads(),
        "device": str(device),
        "gpu": torch.cuda.get_device_name(device) if device.type == "cuda" else None,
        "python": platform.python_version(),
    }
    try:
        info["load_average"] = [round(x, 2) for x in os.getloadavg()]
    except OSError:
        info["load_average"] = None
    return info


def header(info: dict) -> str:
    gpu = info["gpu"] or "no GPU"
    load = info.get("load_average")
    load_text = f", load {load[0]:.2f}/{load[1]:.2f}/{load[2]:.2f} (1/5/15 min)" if load else ""
    return (
        f"Machine: {info['cpu']} ({info['cpu_cores']} cores), {gpu}, torch {info['torch']}, "
        f"{info['threads']} threads, device {info['device']}{load_text}"
    )
