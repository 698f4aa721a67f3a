"""Routes in parallel worker processes, with the results of a serial run.

A closed-loop route is a pure function of (agent, route, config), so routes can run in any process in
any order. `map_routes(fn, items, workers)` forks `workers` processes that inherit `fn` (agents and
their models are not pickled) and returns `[fn(item) for item in items]` in order. Each worker plans
on one torch thread, as a serial run does (`ClosedLoopConfig.torch_threads`), so the numbers are the
same; `workers <= 1` runs in this process.
"""

from __future__ import annotations

import multiprocessing

import torch

_FN = None


def _init() -> None:
    torch.set_num_threads(1)


def _call(item):
    return _FN(item)


def map_routes(fn, items: list, workers: int = 1) -> list:
    global _FN
    items = list(items)
    if int(workers) <= 1 or len(items) <= 1:
        return [fn(item) for item in items]
    _FN = fn
    try:
        ctx = multiprocessing.get_context("fork")
        with ctx.Pool(min(int(workers), len(items)), initializer=_init) as pool:
            return pool.map(_call, items, chunksize=1)
    finally:
        _FN = None
