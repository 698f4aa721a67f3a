"""`python scripts/closed_loop.py ...` and the `closed_loop=true` hook of train.py, over a composed config.

`run_closed_loop(cfg)` reads the config of `conf/closed_loop.yaml`: which agents (`agent`), which route
set (`routes`, a key of `route_sets`), the simulation (`sim`: controller, vehicle, score, ...), the
checkpoint for the UAD agent, the seed (the learned baselines' fit and torch) and whether to write
animations; it prints and writes the table (summary.md / summary.json) and per-route JSON / GIF under
`<output_dir>/closed_loop/`.
"""

from __future__ import annotations

from pathlib import Path

import torch
from omegaconf import DictConfig, OmegaConf

from uad import run_record as record
from uad.checkpoint import resolve_ckpt_path, run_dir_of
from uad.closed_loop.agents import agent_names, build_agents, fit_inputs, fit_target_distance
from uad.closed_loop.agents.uad import training_run_value
from uad.closed_loop.drive_settings import DRIVE_FILE, apply_drive_settings, describe, read_drive_settings
from uad.closed_loop.evaluate import evaluate_agents
from uad.closed_loop.report import benchmark_line, write_summary
from uad.closed_loop.routes import RouteSetConfig, build_route_set
from uad.closed_loop.runner import ClosedLoopConfig


def route_set(cfg: DictConfig) -> list:
    sets = OmegaConf.to_container(cfg.route_sets, resolve=True)
    if cfg.routes not in sets:
        raise ValueError(f"closed loop: routes={cfg.routes!r} is not one of route_sets {sorted(sets)}")
    return build_route_set(RouteSetConfig(**sets[cfg.routes]))


def drive_seed(seed, ckpt: str | None) -> int:
    """`seed`, or where it is null the seed of the checkpoint's training run (its config_resolved.yaml),
    so that the baselines beside a checkpoint are fitted as its run fitted them; 0 without either."""
    if seed is not None:
        return int(seed)
    return int(training_run_value(ckpt, "seed", 0)) if ckpt else 0


def run_closed_loop(cfg: DictConfig, ckpt_path: str | None = None, out_dir=None, log=print) -> dict:
    """Run the configured agents on the configured routes; returns {agent: summary}."""
    ckpt = ckpt_path or resolve_ckpt_path(
        cfg.ckpt_path, cfg.paths.log_dir, "train", cfg.get("train_run", "**")
    )
    seed = drive_seed(cfg.seed, ckpt)
    torch.manual_seed(seed)
    names = agent_names(
        OmegaConf.to_container(cfg.agent) if OmegaConf.is_list(cfg.agent) else cfg.agent, ckpt is not None
    )
    fit = cfg.baselines_fit

    run = fit.get("run")
    if run == "checkpoint":
        if ckpt is None:
            raise ValueError(
                "closed loop: baselines_fit.run=checkpoint needs ckpt_path=<run dir or checkpoint>"
            )
        run = run_dir_of(ckpt)

    def fitted():
        where = f"the training data of {run}" if run else f"the {fit.split} split's planning inputs"
        log(f"fitting the non-visual baselines on {where} ...")
        return fit_inputs(fit.split, fit.get("num_scenes"), run)

    uad_model, release = (
        OmegaConf.to_container(v, resolve=True) if OmegaConf.is_config(v) else v
        for v in (cfg.get("uad_model", {}), cfg.get("uad_stop_release"))
    )
    drive = read_drive_settings(ckpt) if ckpt and cfg.get("drive_settings", True) else {}
    if drive:
        uad_model, release = apply_drive_settings(drive, uad_model, release)
        log(f"the run's drive settings ({run_dir_of(ckpt) / DRIVE_FILE}): {describe(drive)}")
    agents = build_agents(
        names, ckpt, seed, fitted, int(cfg.queue_length), fit_target_distance(run), uad_model, release
    )
    routes = route_set(cfg)
    sim = ClosedLoopConfig.from_dict(OmegaConf.to_container(cfg.sim, resolve=True))
    out = Path(out_dir or cfg.paths.output_dir) / "closed_loop"
    log(f"{len(routes)} routes ({cfg.routes}): " + ", ".join(f"{r.name} {'/'.join(r.turns)}" for r in routes))
    summaries, results = evaluate_agents(
        agents,
        routes,
        sim,
        out,
        bool(cfg.animate),
        OmegaConf.to_container(cfg.animation, resolve=True),
        log,
        int(cfg.get("workers", 1)),
    )
    titles = {a.name: a.title for a in agents}
    header = (
        f"## Closed loop, route set `{cfg.routes}` ({len(routes)} routes"
        + (f", checkpoint {ckpt}" if ckpt else "")
        + ")"
    )
    markdown = write_summary(out, summaries, results, titles, header)
    record.write_record(
        out,
        "closed_loop",
        summaries,
        seed=seed,
        checkpoint=ckpt,
        routes=cfg.routes,
        route_set=OmegaConf.to_container(cfg.route_sets[cfg.routes], resolve=True),
        sim=OmegaConf.to_container(cfg.sim, resolve=True),
        uad_model=uad_model,
        uad_stop_release=release,
        drive_settings=drive or None,
    )
    log("\n" + markdown)
    for name, s in summaries.items():
        log(f"benchmark {name}: {benchmark_line(s)}")
    return summaries


def closed_loop_after_fit(
    ckpt_path: str, output_dir, loggers: list, step: int, routes=True, overrides=(), log=print
) -> dict:
    """train.py's `closed_loop=true` (or `=<route set name>`): the UAD agent of the trained checkpoint
    on the default (or named) routes of conf/closed_loop.yaml (plus dotlist `overrides`), written
    under the training run dir and logged as `closed_loop/*` to every logger; returns those metrics."""
    cfg = closed_loop_config([*([f"routes={routes}"] if isinstance(routes, str) else []), *overrides])
    cfg.agent = ["uad"]
    summary = run_closed_loop(cfg, ckpt_path=ckpt_path, out_dir=output_dir, log=log)["uad"]
    metrics = {
        f"closed_loop/{k}": float(summary[k]) for k in ("ds", "rc", "rc_in_lanes", "penalty", "outside_share")
    }
    metrics.update({f"closed_loop/{k}_per_km": float(v) for k, v in summary["per_km"].items()})
    for logger in loggers:
        logger.log_metrics(metrics, step=step)
    return metrics


def val_drive(ckpt_path: str, out_dir, routes: str, overrides=(), workers: int = 1, log=print) -> dict:
    """The UAD agent of a checkpoint on one route set of conf/closed_loop.yaml; its summary."""
    cfg = closed_loop_config(overrides)
    cfg.agent, cfg.routes, cfg.animate, cfg.workers = ["uad"], routes, False, int(workers)
    return run_closed_loop(cfg, ckpt_path=ckpt_path, out_dir=out_dir, log=log)["uad"]


def closed_loop_config(overrides=()) -> DictConfig:
    """conf/closed_loop.yaml with dotlist overrides (outside a Hydra app: no paths interpolation)."""
    from uad import CONFIG_DIR

    cfg = OmegaConf.load(Path(CONFIG_DIR) / "closed_loop.yaml")
    return OmegaConf.merge(cfg, OmegaConf.from_dotlist(list(overrides)))


def run_aggregation_config(cfg: DictConfig, log=print) -> list[dict]:
    """`scripts/aggregate.py`: on-policy aggregation rounds (conf/aggregate.yaml)."""
    from uad.closed_loop.aggregation import AggregationConfig, run_aggregation

    config = AggregationConfig(**OmegaConf.to_container(cfg.aggregation, resolve=True))
    overrides = [f"experiment={cfg.recipe}", *cfg.train_overrides]
    closed = list(cfg.closed_loop_overrides)

    def score(ckpt, out_dir):
        return val_drive(ckpt, out_dir, cfg.val_routes, closed, config.workers, log)

    init = resolve_ckpt_path(cfg.init_ckpt, cfg.paths.log_dir, "train", "**")
    sim = ClosedLoopConfig.from_dict(OmegaConf.to_container(closed_loop_config(closed).sim, resolve=True))
    return run_aggregation(
        config, cfg.paths.output_dir, overrides, score, init, list(cfg.finetune_overrides), sim, log
    )
