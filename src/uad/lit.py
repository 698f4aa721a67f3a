"""The LightningModule: thin glue between the model, its losses, the metrics and the optimiser."""

from __future__ import annotations

from collections.abc import Callable

import lightning as L
import torch

from uad.checkpoint import close_finished_epoch
from uad.metrics.breakdown import FlagBreakdown, flags_of
from uad.metrics.per_sample import MODEL, PerSampleRecorder
from uad.optim import param_groups

STAGES = ("val", "test")


class UADLitModule(L.LightningModule):
    """Builds `uad.model.UAD` from a plain config dict (stored in the checkpoint), trains it with
    `model.loss`, and accumulates the open-loop and objectness metrics on val/test.

    Non-visual baselines given to `set_baselines` are scored on the same val/test batches in the same
    pass (no extra rendering); they are not parameters, and training never reads them. After each
    val/test epoch `results[stage]` holds every row's flat metrics: {"model": ..., baseline name: ...},
    and `per_sample[stage]` each sample's NoAvg L2 / collision per step and row, gathered over the
    DDP ranks (`uad.metrics.per_sample`), for paired comparisons of two runs.
    """

    def __init__(
        self,
        model: dict,
        optimizer: Callable | None = None,
        scheduler: Callable | None = None,
        backbone_lr_mult: float = 0.1,
        metrics: dict | None = None,
    ):
        super().__init__()
        from uad.model import UAD

        self.save_hyperparameters({"model": model, "backbone_lr_mult": backbone_lr_mult, "metrics": metrics})
        self.model = UAD.from_dict(model)
        self.optimizer_factory = optimizer
        self.scheduler_factory = scheduler
        self.backbone_lr_mult = backbone_lr_mult
        metrics = metrics or {}
        self.metric_options = {
            "protocols": tuple(metrics.get("protocols", ("uniad", "temavg", "bevplanner"))),
            "by_command": bool(metrics.get("by_command", True)),
        }
        self.planning = torch.nn.ModuleDict({stage: self._planning_metrics() for stage in STAGES})
        self.objectness = torch.nn.ModuleDict({stage: self._objectness_metrics() for stage in STAGES})
        self.set_baselines({})
        self.results: dict = {}
        self.objectness_curves: dict = {}
        self.recorders = {stage: PerSampleRecorder() for stage in STAGES}
        self.per_sample: dict = {}

    def set_baselines(self, baselines: dict) -> None:
        """Score these fitted baselines ({name: `uad.baselines.Baseline`}) beside the model on val/test."""
        self.baselines = dict(baselines)
        rows = ("model", *self.baselines)
        self.baseline_planning = torch.nn.ModuleDict(
            {s: torch.nn.ModuleDict({n: self._planning_metrics() for n in self.baselines}) for s in STAGES}
        )
        # NoAvg on the samples where the expert brakes for an obstacle vs the rest (synthetic town)
        self.braking = torch.nn.ModuleDict(
            {s: torch.nn.ModuleDict({r: FlagBreakdown("braking") for r in rows}) for s in STAGES}
        )

    def _planning_metrics(self):
        from uad.metrics import PlanningMetrics

        return PlanningMetrics(**self.metric_options)

    def _objectness_metrics(self):
        from uad.metrics import ObjectnessMetrics

        return ObjectnessMetrics(by_command=self.metric_options["by_command"])

    def forward(self, batch: dict) -> dict:
        return self.model(batch)

    def training_step(self, batch: dict, batch_idx: int) -> torch.Tensor:
        batch = self.model.perturb_inputs(batch)
        outputs = self.model(batch)
        total, terms = self.model.loss(batch, outputs, step=self.global_step)
        if not torch.isfinite(total):
            values = ", ".join(f"{k}={float(v):.4g}" for k, v in terms.items())
            raise FloatingPointError(
                f"non-finite training loss {float(total.detach())} at global step {self.global_step} "
                f"(epoch {self.current_epoch}, batch {batch_idx}); terms: {values}"
            )
        batch_size = batch["gt_traj"].shape[0]
        self.log("train/loss", total, prog_bar=True, sync_dist=True, batch_size=batch_size)
        for name, value in terms.items():
            self.log(f"train/{name}", value, sync_dist=True, batch_size=batch_size)
        # how far the plan reaches against the GT (metres to the last waypoint, samples whose last step
        # is valid): a planner collapsing to one trajectory, e.g. zero, shows here first
        valid = batch["gt_traj_mask"][:, -1].float()  # (B,)
        count = valid.sum().clamp(min=1)
        reach = (outputs["traj"].detach()[:, -1].norm(dim=-1) * valid).sum() / count
        gt_reach = (batch["gt_traj"][:, -1].norm(dim=-1) * valid).sum() / count
        self.log("train/plan_reach_m", reach, sync_dist=True, batch_size=batch_size)
        self.log("train/gt_reach_m", gt_reach, sync_dist=True, batch_size=batch_size)
        return total

    def _evaluation_step(self, stage: str, batch: dict) -> dict:
        outputs = self.model(batch)
        braking = flags_of(batch, "braking")  # bool [B], or None for a source without the flag
        self.planning[stage].update(outputs["traj"], batch)
        recorder = self.recorders[stage]
        recorder.add_samples(batch)
        recorder.add(MODEL, outputs["traj"], batch)
        if braking is not None:
            self.braking[stage]["model"].update(outputs["traj"], batch, braking)
        for name, baseline in self.baselines.items():
            # a baseline is handed only the keys it reads, as the model only its inputs
            pred = baseline.predict({k: batch[k] for k in baseline.reads}).to(outputs["traj"])
            self.baseline_planning[stage][name].update(pred, batch)
            recorder.add(name, pred, batch)
            if braking is not None:
                self.braking[stage][name].update(pred, batch, braking)
        if "objectness" in outputs and "bev_mask" in batch:
            probs = torch.sigmoid(outputs["objectness"])
            self.objectness[stage].update(
                probs, self.model.objectness_targets(batch["bev_mask"]), batch["command"]
            )
        return outputs

    def validation_step(self, batch: dict, batch_idx: int) -> dict:
        return self._evaluation_step("val", batch)

    def test_step(self, batch: dict, batch_idx: int) -> dict:
        return self._evaluation_step("test", batch)

    def _log_epoch(self, stage: str) -> None:
        # metric states are sums reduced across ranks inside compute(): every rank has the same values
        results = {"model": self.planning[stage].compute()}
        if self.objectness[stage].update_count:
            results["model"].update(self.objectness[stage].compute())
            self.objectness_curves[stage] = self.objectness[stage].curves()
        for name in self.baselines:
            results[name] = self.baseline_planning[stage][name].compute()
        for row, metric in self.braking[stage].items():
            if metric.update_count:
                results[row].update(metric.compute())
        self.results[stage] = results
        self.per_sample[stage] = self.recorders[stage].gather()  # a collective under DDP: every rank
        self.recorders[stage].reset()
        # the logger gets every model metric and each baseline's headline numbers; a metric the source
        # has no ground truth for (None) is not logged rather than logged as a number
        values = {f"{stage}/{k}": v for k, v in results["model"].items()}
        for name in self.baselines:
            values.update(
                {f"{stage}_baseline/{name}/{k}": results[name][k] for k in ("noavg/l2_avg", "noavg/col_avg")}
            )
        self.log_dict(
            {k: torch.as_tensor(v, dtype=torch.float32) for k, v in values.items() if v is not None},
            sync_dist=False,
        )
        metrics = [self.planning[stage], self.objectness[stage], *self.baseline_planning[stage].values()]
        for metric in [*metrics, *self.braking[stage].values()]:
            metric.reset()

    def on_validation_epoch_end(self) -> None:
        self._log_epoch("val")

    def on_test_epoch_end(self) -> None:
        self._log_epoch("test")

    def on_load_checkpoint(self, checkpoint: dict) -> None:
        # runs before the trainer restores its loops from the same dict
        close_finished_epoch(checkpoint)

    def on_save_checkpoint(self, checkpoint: dict) -> None:
        # the wandb run id travels with the checkpoint so that `ckpt_path=last` continues the same run
        for logger in self.loggers:
            if type(logger).__name__ == "WandbLogger":
                checkpoint["wandb_run_id"] = logger.version

    def configure_optimizers(self):
        if self.optimizer_factory is None:
            raise ValueError("UADLitModule needs an `optimizer` (a partial of a torch optimiser) to train")
        lr = self.optimizer_factory.keywords.get("lr", 2e-4)
        optimizer = self.optimizer_factory(param_groups(self.model, lr, self.backbone_lr_mult))
        if self.scheduler_factory is None:
            return optimizer
        # the schedule spans the whole fit unless the config lays it out over an explicit length
        total = self.scheduler_factory.keywords.get("total_steps") or self.trainer.estimated_stepping_batches
        scheduler = self.scheduler_factory(optimizer, total_steps=int(total))
        return {"optimizer": optimizer, "lr_scheduler": {"scheduler": scheduler, "interval": "step"}}
