"""`python train.py [experiment=...]`: fit, then evaluate the best checkpoint on the val split beside
the non-visual baselines (`baseline=[...]`, fitted after the fit on the train split: training never
reads them).

`train(cfg)` is linear: data, model, callbacks, loggers, trainer, fit, evaluate; it returns
`(metrics, objects)` so tests can call it in-process. With `reuse.enabled` (every ablation table) a job
whose resolved config and seed equal a finished run's takes that run's results instead of training
(`uad.run_reuse`).
"""

from __future__ import annotations

import time
from pathlib import Path

import hydra
import lightning as L
from hydra.utils import instantiate
from lightning.pytorch.utilities import rank_zero_info, rank_zero_only
from omegaconf import DictConfig, OmegaConf, open_dict

from uad import CONFIG_DIR, ddp_hydra, run_reuse
from uad import run_record as record
from uad.checkpoint import config_differences, load_checkpoint, resolve_ckpt_path, run_dir_of
from uad.closed_loop.drive_settings import drive_config, wanted, write_drive_settings
from uad.instantiate import instantiate_callbacks, instantiate_loggers
from uad.lit import UADLitModule
from uad.open_loop import Evaluation, run_evaluation, write_report


def train(cfg: DictConfig) -> tuple[dict, dict]:
    started = time.time()
    ddp_hydra.install()
    ddp_env = ddp_hydra.ddp_env_snapshot()
    L.seed_everything(cfg.seed, workers=True)
    output_dir = Path(cfg.paths.output_dir)
    ckpt_path = resolve_ckpt_path(cfg.ckpt_path, cfg.paths.log_dir, cfg.task_name, cfg.run_name)
    model_cfg = OmegaConf.to_container(cfg.model, resolve=True)
    drive_cfg = drive_config(cfg.get("drive"))  # checked before the fit, written after it
    if ckpt_path:
        _continue_run(cfg, ckpt_path, model_cfg)
    save_resolved_config(cfg, output_dir)
    reuse = cfg.get("reuse") or {}
    key = None
    if reuse.get("enabled") and run_reuse.is_launching_process():
        key = run_reuse.fingerprint(cfg, output_dir)
        twin = None
        if not ckpt_path:
            same = (reuse.get("same_code", False), reuse.get("same_machine", True))
            twin = run_reuse.find_twin(reuse.index_dir, key, *same)
        if twin is not None:
            return _reuse(cfg, twin, output_dir, key)

    datamodule = instantiate(cfg.data)
    lit = UADLitModule(
        model=model_cfg,
        optimizer=instantiate(cfg.optimizer),
        scheduler=instantiate(cfg.scheduler),
        backbone_lr_mult=cfg.backbone_lr_mult,
        metrics=OmegaConf.to_container(cfg.metrics, resolve=True),
    )
    init_from = resolve_ckpt_path(cfg.get("init_from"), cfg.paths.log_dir, cfg.task_name, cfg.run_name)
    if init_from and not ckpt_path:
        init_weights(lit, init_from, model_cfg)
    elif lit.model.plan_prior is not None and not ckpt_path:  # a resumed run's checkpoint carries it
        lit.model.fit_plan_prior(datamodule.dataset("train").planning_inputs(), seed=cfg.seed)
    callbacks = instantiate_callbacks(cfg.get("callbacks"))
    loggers = instantiate_loggers(cfg.get("logger"))
    trainer: L.Trainer = instantiate(cfg.trainer, callbacks=callbacks, logger=loggers or False)
    for logger in loggers:
        logger.log_hyperparams(OmegaConf.to_container(cfg, resolve=True))

    objects = {"cfg": cfg, "datamodule": datamodule, "model": lit, "trainer": trainer}
    try:
        trainer.fit(lit, datamodule=datamodule, ckpt_path=ckpt_path)
        metrics = {k: float(v) for k, v in trainer.callback_metrics.items()}
        if cfg.evaluate:
            best = _checkpoint_to_evaluate(trainer, output_dir)
            evaluation = run_evaluation(
                trainer, lit, datamodule, best, split="val", baselines=cfg.baseline, seed=cfg.seed
            )
            rows = evaluation.rows
            markdown = write_report(
                evaluation,
                output_dir,
                title=f"{cfg.run_name} (val)",
                objectness_curves=lit.objectness_curves.get("val"),
            )
            rank_zero_info(f"\nbest checkpoint: {best}\n\n{markdown}")
            metrics.update({f"eval/{k}": v for k, v in evaluation.record_metrics().items()})
            objects.update(rows=rows, evaluation=evaluation, evaluated_ckpt=best)
            if key is not None:
                run_reuse.record_run(reuse.index_dir, key, output_dir)
        drive = {}
        if trainer.is_global_zero and wanted(drive_cfg):
            ckpt = _drive_checkpoint(output_dir, objects.get("evaluated_ckpt"), trainer)
            drive = write_drive_settings(
                output_dir, drive_cfg, ckpt, datamodule.val_dataloader(), rank_zero_info
            )
        if trainer.is_global_zero:
            _write_train_record(cfg, output_dir, trainer, datamodule, metrics, started, key, drive)
        if cfg.get("closed_loop") and trainer.is_global_zero:
            from uad.closed_loop.app import closed_loop_after_fit

            ckpt = objects.get("evaluated_ckpt") or _checkpoint_to_evaluate(trainer, output_dir)
            routes = cfg.closed_loop  # true: the default route set, or a route set's name
            metrics.update(closed_loop_after_fit(ckpt, output_dir, loggers, trainer.global_step, routes))
    finally:
        _finish_wandb(loggers)
        ddp_hydra.end_job(ddp_env)
    return metrics, objects


def _write_train_record(
    cfg, output_dir: Path, trainer, datamodule, metrics: dict, started: float, key: str | None, drive: dict
) -> None:
    """record.json (uad.run_record): seed, budget, fingerprint, the drive rounds the run read, its drive
    settings (drive.yaml), metrics."""
    train_data = datamodule.dataset("train")
    record.write_record(
        output_dir,
        "train",
        metrics,
        seed=int(cfg.seed),
        run_name=cfg.run_name,
        budget={
            "max_steps": int(cfg.trainer.max_steps),
            "steps": int(trainer.global_step),
            "batch_size": int(cfg.data.batch_size),
            "wall_s": round(time.time() - started, 1),
        },
        fingerprint=key or run_reuse.fingerprint(cfg, output_dir),  # the reuse key, when reuse made one
        init_from=cfg.get("init_from"),
        train_samples=len(train_data),
        drive_rounds=list(getattr(train_data, "round_paths", [])),
        drive_settings=drive or None,
    )


def _reuse(cfg: DictConfig, twin: Path, output_dir: Path, key: str) -> tuple[dict, dict]:
    """This job's results are its twin's (same fingerprint): copy them, train nothing."""
    evaluation = Evaluation.from_json(run_reuse.adopt(twin, output_dir, key))
    rank_zero_info(f"reusing {twin}: a finished run with this job's resolved config and seed ({key})")
    metrics = {f"eval/{k}": v for k, v in evaluation.record_metrics().items()}
    return metrics, {"cfg": cfg, "reused_from": twin, "evaluation": evaluation, "rows": evaluation.rows}


def _checkpoint_to_evaluate(trainer: L.Trainer, output_dir: Path) -> str:
    """The best checkpoint, else the last one; a fit that ended before any save (max_time / max_steps
    inside an epoch without validation) saves its final weights so evaluation reads a file too."""
    callback = trainer.checkpoint_callback
    for path in (callback.best_model_path, callback.last_model_path) if callback else ():
        if path and Path(path).is_file():
            return path
    final = output_dir / "checkpoints" / "final.ckpt"
    trainer.save_checkpoint(final)
    return str(final)


def _drive_checkpoint(output_dir: Path, evaluated: str | None, trainer: L.Trainer) -> str:
    """The checkpoint `closed_loop.py ckpt_path=<run dir>` drives (last.ckpt), which the drive settings
    are calibrated on; the evaluated one where the run keeps no last.ckpt."""
    last = output_dir / "checkpoints" / "last.ckpt"
    return str(last) if last.is_file() else evaluated or _checkpoint_to_evaluate(trainer, output_dir)


def init_weights(lit: UADLitModule, ckpt_path: str, model_cfg: dict) -> None:
    """`init_from`: start the fit from a checkpoint's model weights (a fresh optimiser, schedule and
    step count: fine-tuning, e.g. an aggregation round), refusing a checkpoint of another architecture.
    The one difference allowed is a head the checkpoint lacks (`ADDABLE_HEADS`): it starts fresh."""
    checkpoint = load_checkpoint(ckpt_path)
    diffs = config_differences(checkpoint["hyper_parameters"]["model"], model_cfg)
    added = [h for h, key in ADDABLE_HEADS.items() if any(d.startswith(f"model.{key}.") for d in diffs)]
    others = [d for d in diffs if not any(d.startswith(f"model.{ADDABLE_HEADS[h]}.") for h in added)]
    if others:
        raise ValueError(f"init_from={ckpt_path}: its model config differs:\n  " + "\n  ".join(others))
    state = {k[len("model.") :]: v for k, v in checkpoint["state_dict"].items() if k.startswith("model.")}
    if any(k.split(".")[0] in added for k in state):
        raise ValueError(
            f"init_from={ckpt_path}: it already has the head(s) {added}, with other settings:\n  "
            + "\n  ".join(diffs)
        )
    missing, unexpected = lit.model.load_state_dict(state, strict=not added)
    if unexpected or any(k.split(".")[0] not in added for k in missing):
        raise ValueError(
            f"init_from={ckpt_path}: weights do not match (missing {missing}, unexpected {unexpected})"
        )
    rank_zero_info(
        f"model weights initialised from {ckpt_path}" + (f"; new head(s) {added}" if added else "")
    )


# heads a fine-tune may add to a checkpoint that lacks them: module name -> its model config key
ADDABLE_HEADS = {"contact": "ground_contact"}


def _continue_run(cfg: DictConfig, ckpt_path: str, model_cfg: dict) -> None:
    """Resume into the original run: same checkpoint folder, logger folders and wandb run."""
    checkpoint = load_checkpoint(ckpt_path)
    diffs = config_differences(checkpoint["hyper_parameters"]["model"], model_cfg)
    if diffs:
        raise ValueError(
            f"cannot resume from {ckpt_path}: its model config differs:\n  " + "\n  ".join(diffs)
        )
    run_dir = run_dir_of(ckpt_path)
    with open_dict(cfg):
        if cfg.get("callbacks") and cfg.callbacks.get("model_checkpoint"):
            cfg.callbacks.model_checkpoint.dirpath = str(run_dir / "checkpoints")
        for node in (cfg.get("logger") or {}).values():
            if node is not None and "save_dir" in node:
                node.save_dir = str(run_dir)
            if node is not None and "wandb_run_id" in checkpoint and "id" in node:
                node.id = checkpoint["wandb_run_id"]
    rank_zero_info(f"resuming {ckpt_path} into {run_dir}")


@rank_zero_only
def save_resolved_config(cfg: DictConfig, output_dir: Path) -> None:
    output_dir.mkdir(parents=True, exist_ok=True)
    OmegaConf.save(cfg, output_dir / "config_resolved.yaml", resolve=True)


def _finish_wandb(loggers: list) -> None:
    if any(type(logger).__name__ == "WandbLogger" for logger in loggers):
        import wandb

        wandb.finish()


@hydra.main(version_base="1.3", config_path=CONFIG_DIR, config_name="train")
def main(cfg: DictConfig) -> float | None:
    try:
        metrics, _ = train(cfg)
    except Exception:
        # Hydra's sweeper runs the remaining jobs and re-raises only the first failure at the end:
        # keep each job's traceback in its own run dir (scripts/make_tables.py shows the last line)
        import traceback

        Path(cfg.paths.output_dir).mkdir(parents=True, exist_ok=True)
        Path(cfg.paths.output_dir, "error.txt").write_text(traceback.format_exc())
        raise
    # the value a Hydra sweeper optimises: validation L2 (NoAvg) of the final evaluation
    return metrics.get("eval/noavg/l2_avg")


if __name__ == "__main__":
    main()
