"""`python eval.py ckpt_path=... [data=...]`: every protocol on one split of a checkpoint (the command;
the evaluation itself is `uad.open_loop`).

Writes metrics.json, tables.md and the objectness PR/ROC figure into the run directory, with every
non-visual baseline of `baseline=[...]` scored on the same batches. A checkpoint
whose model config differs from the composed one is refused, naming each differing key.
"""

from __future__ import annotations

from pathlib import Path

import hydra
import lightning as L
from hydra.utils import instantiate
from lightning.pytorch.utilities import rank_zero_info
from omegaconf import DictConfig, OmegaConf

from uad import CONFIG_DIR
from uad import run_record as record
from uad.checkpoint import config_differences, load_checkpoint, resolve_ckpt_path
from uad.lit import UADLitModule
from uad.open_loop import run_evaluation, write_report


def evaluate(cfg: DictConfig) -> tuple[dict, dict]:
    L.seed_everything(cfg.seed, workers=True)
    ckpt_path = resolve_ckpt_path(cfg.ckpt_path, cfg.paths.log_dir, "train", cfg.run_name)
    checkpoint = load_checkpoint(ckpt_path)
    saved_model = checkpoint["hyper_parameters"]["model"]
    diffs = config_differences(saved_model, OmegaConf.to_container(cfg.model, resolve=True))
    if diffs and cfg.strict_model_config:
        raise ValueError(
            f"checkpoint {ckpt_path} was trained with a different model config:\n  "
            + "\n  ".join(diffs)
            + "\ncompose the same model (e.g. the experiment it was trained with) or set strict_model_config=false"
        )
    lit = UADLitModule(model=saved_model, metrics=OmegaConf.to_container(cfg.metrics, resolve=True))
    datamodule = instantiate(cfg.data)
    trainer: L.Trainer = instantiate(cfg.trainer, logger=False, callbacks=[], enable_checkpointing=False)
    evaluation = run_evaluation(
        trainer, lit, datamodule, ckpt_path, split=cfg.split, baselines=cfg.baseline, seed=cfg.seed
    )
    stage = "test" if cfg.split == "test" else "val"
    markdown = write_report(
        evaluation,
        Path(cfg.paths.output_dir),
        title=f"{ckpt_path} ({cfg.split})",
        objectness_curves=lit.objectness_curves.get(stage),
    )
    rank_zero_info(f"\n{markdown}")
    if trainer.is_global_zero:
        record.write_record(
            cfg.paths.output_dir,
            "eval",
            evaluation.record_metrics(),
            seed=int(cfg.seed),
            checkpoint=str(ckpt_path),
            split=cfg.split,
        )
    objects = {
        "cfg": cfg,
        "model": lit,
        "datamodule": datamodule,
        "trainer": trainer,
        "evaluation": evaluation,
    }
    return evaluation.rows, objects


@hydra.main(version_base="1.3", config_path=CONFIG_DIR, config_name="eval")
def main(cfg: DictConfig) -> None:
    evaluate(cfg)


if __name__ == "__main__":
    main()
