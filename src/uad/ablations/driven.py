"""The drives of an ablation multirun: each job's checkpoint driven closed loop, read per route.

`scripts/drive_ablation.py <multirun> --tag <tag>` drives every finished job with `scripts/closed_loop.py`
into `<job>/<tag>/` (a job that reused a twin drives the twin's checkpoint, into the twin's run dir: one
drive per checkpoint, whichever tables hold it). Here a job's drive is its route JSONs
(`<run>/<tag>/closed_loop/uad/<route>.json`), and a row's drives give,
per seed, the values the paired bootstrap of `uad.ablations.paired` compares:

- per route (paired by route name): `ds`, `rc`, `penalty`, `outside_share` as the route JSON has them,
  and `col_km`, the collisions that began on the route per km of the route's length (the length, not
  the distance driven, so a car that stands still scores 0 on the same scale as one that drives);
- per junction passage (paired by route and passage index, `uad.closed_loop.junctions`): `turn_<command>`,
  1 when the passage was driven in lane, 0 when it left the lane, collided or was blocked; passages the
  route ended before are not counted (a pair needs both rows to reach it).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from uad.ablations.jobs import Job, finished
from uad.ablations.spec import COMMANDS, Claim

ROUTE_METRICS = ("ds", "rc", "penalty", "outside_share", "col_km")
TURN_METRICS = tuple(f"turn_{c}" for c in COMMANDS)


@dataclass
class Drive:
    job: Job
    routes: list[dict]  # the route JSONs of agent uad, in route-name order

    @property
    def seed(self):
        return self.job.seed


def drive_dir(job: Job, tag: str) -> Path:
    """Where the job's checkpoint is driven under `tag`: in its own run dir, or its twin's if it reused one."""
    return Path(job.reused_from or job.path) / tag


def load_drive(job: Job, tag: str, agent: str = "uad") -> Drive | None:
    """The job's drive under `tag`, None when it has no route JSON of `agent` there."""
    files = sorted((drive_dir(job, tag) / "closed_loop" / agent).glob("*.json"))
    if not files:
        return None
    return Drive(job, [json.loads(f.read_text()) for f in files])


def find_drives(jobs: dict[str, list[Job]], tag: str) -> dict[str, list[Drive]]:
    """{row key: [Drive]} of every counted finished job that was driven under `tag`."""
    out = {}
    for row, row_jobs in jobs.items():
        drives = [d for d in (load_drive(j, tag) for j in finished(row_jobs)) if d is not None]
        if drives:
            out[row] = drives
    return out


def route_metric(route: dict, metric: str) -> float:
    if metric == "col_km":
        collisions = sum(1 for i in route["infractions"] if i["kind"].startswith("collision"))
        return 1000.0 * collisions / route["length_m"]
    return float(route[metric])


def seed_values(drives: list[Drive] | None, metric: str) -> dict:
    """{seed: (keys [N], values [N])}: per route, or per reached passage of one command (`turn_<c>`)."""
    out = {}
    for drive in drives or []:
        keys, values = [], []
        for route in drive.routes:
            if metric in TURN_METRICS:
                command = metric.removeprefix("turn_")
                for k, passage in enumerate(route.get("junctions", [])):
                    if passage["command"] == command and passage["outcome"] != "not_reached":
                        keys.append(f"{route['route']}#{k}")
                        values.append(float(passage["outcome"] == "in_lane"))
            else:
                keys.append(route["route"])
                values.append(route_metric(route, metric))
        out[drive.seed] = (np.array(keys), np.array(values))
    return out


def closed_loop_claim(claim: Claim) -> tuple[str, int]:
    """(metric, sign) of an open-loop claim read closed loop: a lower L2 is a higher DS, a lower
    collision rate fewer collisions per km; a claim on one command's samples (Tab. 7) is read on that
    command's junction passages, where lower L2 or collision is a higher share driven in lane."""
    if claim.command is not None:
        return f"turn_{claim.command}", -claim.sign
    if claim.metric.startswith("l2"):
        return "ds", -claim.sign
    return "col_km", claim.sign


def mean_std(values: list[float]) -> str:
    if not values:
        return "-"
    if len(values) == 1:
        return f"{values[0]:.2f}"
    return f"{np.mean(values):.2f} ± {np.std(values, ddof=1):.2f}"


def turn_cell(drives: list[Drive] | None, command: str) -> str:
    """Passages of `command` driven in lane over those reached, pooled over the row's seeds."""
    values = np.concatenate([v for _, v in seed_values(drives, f"turn_{command}").values()] or [[]])
    if not len(values):
        return "n/a"
    return f"{100 * values.mean():.0f} % of {len(values)}"
