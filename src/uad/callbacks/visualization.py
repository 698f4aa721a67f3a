"""Logs a prediction figure every N validation batches to every logger that takes images."""

from __future__ import annotations

import lightning as L
import matplotlib.pyplot as plt


class VisualizationCallback(L.Callback):
    def __init__(self, every_n_val_batches: int = 50, max_figures_per_epoch: int = 2):
        if every_n_val_batches < 1:
            raise ValueError(f"every_n_val_batches must be >= 1, got {every_n_val_batches}")
        self.every_n_val_batches = every_n_val_batches
        self.max_figures_per_epoch = max_figures_per_epoch
        self._logged = 0

    def on_validation_epoch_start(self, trainer, pl_module) -> None:
        self._logged = 0

    def on_validation_batch_end(
        self, trainer, pl_module, outputs, batch, batch_idx, dataloader_idx=0
    ) -> None:
        if not trainer.is_global_zero or trainer.sanity_checking or not trainer.loggers:
            return
        if batch_idx % self.every_n_val_batches or self._logged >= self.max_figures_per_epoch:
            return
        from uad.visualization import prediction_figure

        fig = prediction_figure(batch, outputs, 0, pl_module.model)
        tag = f"val/prediction_{self._logged}"
        for logger in trainer.loggers:
            kind = type(logger).__name__
            if kind == "TensorBoardLogger":
                logger.experiment.add_figure(tag, fig, global_step=trainer.global_step)
            elif kind == "WandbLogger":
                import wandb

                logger.experiment.log({tag: wandb.Image(fig), "trainer/global_step": trainer.global_step})
        plt.close(fig)
        self._logged += 1
