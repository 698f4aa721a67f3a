"""On-policy aggregation (DAgger) with the town's expert as the teacher (DESIGN.md §11).

Round 0 fits the training recipe (`train.py` with `train_overrides`) or starts from `init_ckpt`. Each
round r >= 1 then drives the latest checkpoint closed loop on routes of a *training* town seed
(`round_routes`: scene indices of their own per round, never a route set's seed), with the expert
labelling every tick from the ego's actual state and, in a share `mix[r]` of the ticks, driving
(DAgger's beta), with as many extra route crossers as the recipe's recovery drives (`crossers`); the
drives become one round file (`rounds/round_<r>.json`, a key per tick, no pixels,
with the checkpoint and routes as provenance). The recipe is then fine-tuned from the latest weights
(`init_from`) for `finetune_steps` on the clean data, its recovery data and every round so far (the
rounds drawn `round_share` of the time, `data.driven_share`), and
driven on the validation route set (`val_routes`, a town seed of its own): `aggregation.md` is the
per-round table. Every fit is a `train.py` run in its own directory (`round_<r>/train`), with its
config and the rounds it read in `config_resolved.yaml`.

Run again into the same directory, the loop resumes: a round file, a finished fit (its `metrics.json`
beside its checkpoint) and a val drive of that fit (`round_<r>/closed_loop/summary.json`) that are
there already are read, not redone, so an interrupted loop loses at most the step it was in.
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from uad.closed_loop.parallel import map_routes
from uad.closed_loop.recording import DriveRecording
from uad.closed_loop.routes import RouteSetConfig, build_route_set
from uad.closed_loop.runner import ClosedLoopConfig, run_route

COLUMNS = ("ds", "rc", "penalty", "outside_share")


@dataclass
class AggregationConfig:
    rounds: int = 2  # aggregation rounds after the initial fit
    routes_per_round: int = 12  # training routes driven per round
    route_length: float = 150.0  # m
    town_seed: int = 1001  # a training town seed
    first_index: int = 3000  # round r scans scene indices from first_index + (r - 1) * index_stride
    index_stride: int = 1000
    mix: list = field(default_factory=lambda: [0.5, 0.25])  # per round: share of ticks the expert drives
    finetune_steps: int = 600  # optimiser steps per round, from the previous round's weights
    round_share: float | None = 0.3  # share of the fine-tuning draws from the rounds (null: uniform)
    takeover_distance: float = 2.0  # m from the route beyond which the expert drives (a safety driver)
    workers: int = 2  # routes driven in parallel processes
    crossers: int | None = None  # extra route crossers per drive (null: the round-0 run's recovery.crossers)

    def __post_init__(self):
        if self.crossers is not None and int(self.crossers) < 0:
            raise ValueError(f"aggregation: crossers must be >= 0 or null, got {self.crossers}")
        if self.rounds < 0 or self.routes_per_round < 1 or self.finetune_steps < 1:
            raise ValueError(
                "aggregation: need rounds >= 0, routes_per_round >= 1 and finetune_steps >= 1, got "
                f"{self.rounds}, {self.routes_per_round}, {self.finetune_steps}"
            )
        if len(self.mix) < self.rounds or any(not 0 <= float(m) <= 1 for m in self.mix):
            raise ValueError(
                f"aggregation: mix needs one share in [0, 1] per round ({self.rounds}), got {list(self.mix)}"
            )


def round_routes(config: AggregationConfig, round_index: int, crossers: int = 0) -> list:
    """The training routes of round `round_index` (>= 1): their own scene indices per round, with
    `crossers` more walkers crossing each (as the recipe's recovery drives have them)."""
    start = config.first_index + (round_index - 1) * config.index_stride
    routes = RouteSetConfig(
        town_seed=config.town_seed,
        count=config.routes_per_round,
        length=config.route_length,
        first_index=start,
        reserved_seeds=(),
    )
    return [
        replace(spec, crossers=int(crossers)) for spec in build_route_set(routes, limit=config.index_stride)
    ]


def round_crossers(config: AggregationConfig, ckpt: str) -> int:
    """The crossers of the rounds' drives: the config's, else those of the recovery drives of the run
    that wrote `ckpt` (<run>/checkpoints/<name>.ckpt), so the on-policy drives meet the town the
    recipe's own drives met."""
    if config.crossers is not None:
        return int(config.crossers)
    from uad.checkpoint import run_dir_of

    resolved = run_dir_of(ckpt) / "config_resolved.yaml"
    if not resolved.is_file():
        raise FileNotFoundError(
            f"aggregation: {resolved} does not exist, so the crossers of {ckpt}'s recovery drives are "
            "unknown; set aggregation.crossers"
        )
    from omegaconf import OmegaConf

    recovery = OmegaConf.load(resolved).data.dataset.get("recovery") or {}
    return int(recovery.get("crossers") or 0)


def drive_round(
    agent, routes: list, mix: float, sim: ClosedLoopConfig, workers: int = 1, takeover: float = float("inf")
) -> list[dict]:
    """The agent drives every route with the expert as teacher; returns the recorded episodes."""
    from uad.closed_loop.agents import ExpertAgent

    def drive(spec):
        rng = np.random.default_rng([int(spec.seed), int(spec.index), int(round(1000 * mix))])
        recording = DriveRecording(teacher=ExpertAgent(), mix=mix, rng=rng, takeover_distance=takeover)
        result = run_route(agent, spec, sim, recording=recording)
        return recording.episode(result)

    return map_routes(drive, routes, workers)


def train_round(out_dir: Path, overrides: list[str], log=print) -> str:
    """One `train.py` fit into `out_dir`; returns the checkpoint it evaluated (its last weights)."""
    command = [sys.executable, "-m", "uad.train", *overrides, f"hydra.run.dir={out_dir}"]
    log("$ " + " ".join(command[1:]))
    subprocess.run(command, check=True)
    for name in ("last.ckpt", "final.ckpt"):
        path = out_dir / "checkpoints" / name
        if path.is_file():
            return str(path)
    raise FileNotFoundError(f"aggregation: the fit in {out_dir} wrote no checkpoints/last.ckpt")


def run_aggregation(
    config: AggregationConfig,
    out_dir,
    train_overrides: list[str],
    val_score,
    init_ckpt: str | None = None,
    finetune_overrides: tuple = (),
    sim: ClosedLoopConfig | None = None,
    log=print,
) -> list[dict]:
    """The whole loop (module doc); `val_score(ckpt, round dir)` returns the val route set summary.
    Returns one row per round and writes aggregation.json / aggregation.md into `out_dir`."""
    from uad.closed_loop.agents import UADAgent
    from uad.data.synthetic.driven import load_round, save_round

    out, sim = Path(out_dir), sim or ClosedLoopConfig()
    out.mkdir(parents=True, exist_ok=True)
    ckpt, fitted = (
        (init_ckpt, False) if init_ckpt else fit_round(out / "round_0" / "train", list(train_overrides), log)
    )
    rows = [_row(0, ckpt, [], score_round(val_score, ckpt, out / "round_0", fitted, log))]
    _write(out, rows, config)
    rounds: list[str] = []
    crossers = round_crossers(config, ckpt) if config.rounds else 0
    for r in range(1, config.rounds + 1):
        routes = round_routes(config, r, crossers)
        mix = float(config.mix[r - 1])
        round_file = out / "rounds" / f"round_{r}.json"
        if round_file.is_file() and not fitted:
            log(f"round {r}: reading its drives from {round_file}")
            episodes = load_round(round_file)["episodes"]
        else:
            log(
                f"round {r}: {Path(ckpt).name} drives {len(routes)} training routes (expert drives {mix:.0%})"
            )
            episodes = drive_round(UADAgent(ckpt), routes, mix, sim, config.workers, config.takeover_distance)
            provenance = {"round": r, "checkpoint": ckpt, "routes": [s.name for s in routes], "mix": mix}
            save_round(round_file, "aggregation", episodes, provenance)
        rounds.append(str(round_file))
        overrides = [
            *train_overrides,
            *finetune_overrides,
            f"init_from={ckpt}",
            f"trainer.max_steps={config.finetune_steps}",
            "data.dataset.driven=[" + ",".join(rounds) + "]",
            f"data.driven_share={'null' if config.round_share is None else config.round_share}",
        ]
        ckpt, fitted = fit_round(out / f"round_{r}" / "train", overrides, log, redo=fitted)
        rows.append(_row(r, ckpt, episodes, score_round(val_score, ckpt, out / f"round_{r}", fitted, log)))
        _write(out, rows, config)
    return rows


def fit_round(out_dir: Path, overrides: list[str], log=print, redo: bool = False) -> tuple[str, bool]:
    """(checkpoint, whether it was fitted now): a finished fit in `out_dir` is read unless `redo`
    (an earlier round was refitted, so this one's data or start weights are new)."""
    if not redo and (out_dir / "metrics.json").is_file():
        for name in ("last.ckpt", "final.ckpt"):
            if (out_dir / "checkpoints" / name).is_file():
                log(f"reading the finished fit {out_dir}")
                return str(out_dir / "checkpoints" / name), False
    return train_round(out_dir, overrides, log), True


def score_round(val_score, ckpt: str, round_dir: Path, fitted: bool, log=print) -> dict:
    """The val summary of a round's checkpoint: its earlier drive when the fit was not redone."""
    summary = round_dir / "closed_loop" / "summary.json"
    if not fitted and summary.is_file():
        log(f"reading the val drive {summary}")
        return json.loads(summary.read_text())["uad"]
    return val_score(ckpt, round_dir)


def _row(r: int, ckpt: str, episodes: list, summary: dict) -> dict:
    ticks = sum(len(e["ticks"]) for e in episodes)
    expert = sum(t["teacher_drives"] for e in episodes for t in e["ticks"])
    return {
        "round": r,
        "checkpoint": ckpt,
        "samples_added": ticks,
        "expert_driven_ticks": expert,
        "train_route_ds": float(np.mean([e["ds"] for e in episodes])) if episodes else None,
        **{k: float(summary[k]) for k in COLUMNS},
        "ends": summary["ends"],
    }


def _write(out: Path, rows: list[dict], config: AggregationConfig) -> None:
    (out / "aggregation.json").write_text(json.dumps({"config": asdict(config), "rounds": rows}, indent=2))
    lines = [
        "| round | samples added | expert-driven ticks | DS on its training routes | val DS | val RC | "
        "penalty | outside lanes | completed / blocked / timeout / deviated |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for row in rows:
        ends = row["ends"]
        train_ds = "–" if row["train_route_ds"] is None else f"{row['train_route_ds']:.1f}"
        lines.append(
            f"| {row['round']} | {row['samples_added']} | {row['expert_driven_ticks']} | {train_ds} | "
            f"{row['ds']:.1f} | {row['rc']:.1f} | {row['penalty']:.2f} | {100 * row['outside_share']:.1f} % | "
            f"{ends['completed']} / {ends['blocked']} / {ends['timeout']} / {ends['route_deviation']} |"
        )
    (out / "aggregation.md").write_text("\n".join(lines) + "\n")
