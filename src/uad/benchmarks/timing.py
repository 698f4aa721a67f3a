"""Stage clocks and summaries: `perf_counter` on the CPU, CUDA events on a GPU; peak memory.

A `Clock` is marked at every stage boundary of one iteration; `laps()` returns the milliseconds
between consecutive marks. On CUDA the marks are events on the current stream and `laps()`
synchronises once, so timing does not serialise the stages beyond what the work itself does.
"""

from __future__ import annotations

import contextlib
import re
import resource
import time
from pathlib import Path

import numpy as np
import torch

PRECISIONS = {"32-true": None, "32": None, "bf16-mixed": torch.bfloat16, "16-mixed": torch.float16}


class Clock:
    def __init__(self, device: torch.device):
        self.cuda = device.type == "cuda"
        self.marks: list = []

    def mark(self) -> None:
        if self.cuda:
            event = torch.cuda.Event(enable_timing=True)
            event.record()
            self.marks.append(event)
        else:
            self.marks.append(time.perf_counter())

    def laps(self) -> list[float]:
        """Milliseconds between consecutive marks; clears the marks."""
        marks, self.marks = self.marks, []
        if self.cuda:
            torch.cuda.synchronize()
            return [a.elapsed_time(b) for a, b in zip(marks, marks[1:])]
        return [1000.0 * (b - a) for a, b in zip(marks, marks[1:])]


class ModuleClock:
    """Forward milliseconds of named modules, summed per step: where the forward phase goes.

    Each module's time is inclusive (a module that holds another counts its time too) and sums every
    call in the step (the direction-aware views call the head once more). Forward hooks mark the
    module's start and end; on CUDA they read the clock without synchronising, so use it on the CPU.
    """

    def __init__(self, modules: dict):
        self.steps: dict[str, list[float]] = {name: [] for name in modules}
        self._open: dict[str, float] = {}
        self._step: dict[str, float] = dict.fromkeys(modules, 0.0)
        self._handles = []
        for name, module in modules.items():
            self._handles.append(module.register_forward_pre_hook(self._start(name)))
            self._handles.append(module.register_forward_hook(self._stop(name)))

    def _start(self, name):
        def hook(module, args):
            self._open[name] = time.perf_counter()

        return hook

    def _stop(self, name):
        def hook(module, args, output):
            self._step[name] += 1000.0 * (time.perf_counter() - self._open.pop(name))

        return hook

    def end_step(self, keep: bool) -> None:
        """Close a step: its sums are kept (a timed step) or dropped (warm-up)."""
        for name, ms in self._step.items():
            if keep:
                self.steps[name].append(ms)
            self._step[name] = 0.0

    def close(self) -> None:
        for handle in self._handles:
            handle.remove()


def summarize(values: list[float]) -> dict:
    """Median and spread (interquartile range and p10-p90) of a list of milliseconds."""
    v = np.asarray(values, dtype=np.float64)
    p10, p25, p50, p75, p90 = np.percentile(v, [10, 25, 50, 75, 90])
    return {
        "median": float(p50),
        "p25": float(p25),
        "p75": float(p75),
        "p10": float(p10),
        "p90": float(p90),
        "mean": float(v.mean()),
        "n": int(v.size),
    }


def autocast(device: torch.device, precision: str):
    """torch.autocast for a Lightning-style precision string ('32-true', 'bf16-mixed', '16-mixed')."""
    precision = str(precision)
    if precision not in PRECISIONS:
        raise ValueError(f"precision={precision!r} is not one of {sorted(PRECISIONS)}")
    dtype = PRECISIONS[precision]
    if dtype is None:
        return contextlib.nullcontext()
    if dtype is torch.float16 and device.type != "cuda":
        raise ValueError("precision='16-mixed' needs a CUDA device (use bf16-mixed on the CPU)")
    return torch.autocast(device.type, dtype=dtype)


def resolve_device(name: str) -> torch.device:
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    device = torch.device(name)
    if device.type == "cuda" and not torch.cuda.is_available():
        raise ValueError(f"device={name!r} but CUDA is not available (use device=auto or cpu)")
    return device


class PeakMemory:
    """Peak memory over a block: CUDA max_memory_allocated, else the process's peak RSS.

    The RSS high-water mark is reset through /proc/self/clear_refs (Linux) so each block gets its own
    peak; where that is not possible the value is the process peak so far (`reset: false`).
    """

    def __init__(self, device: torch.device):
        self.device = device
        self.kind = "cuda_max_allocated" if device.type == "cuda" else "cpu_peak_rss"
        self.reset = True
        self.mb: float | None = None

    def __enter__(self) -> PeakMemory:
        if self.device.type == "cuda":
            torch.cuda.reset_peak_memory_stats(self.device)
        else:
            try:
                Path("/proc/self/clear_refs").write_text("5")
            except OSError:
                self.reset = False
        return self

    def __exit__(self, *exc) -> None:
        if self.device.type == "cuda":
            self.mb = torch.cuda.max_memory_allocated(self.device) / 2**20
            return
        status = Path("/proc/self/status")
        match = re.search(r"VmHWM:\s+(\d+) kB", status.read_text()) if status.exists() else None
        if match:
            self.mb = int(match.group(1)) / 1024
        else:  # ru_maxrss is in kB on Linux
            self.mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
            self.reset = False

    def to_dict(self) -> dict:
        return {"peak_memory_mb": self.mb, "memory_kind": self.kind, "memory_reset": self.reset}
