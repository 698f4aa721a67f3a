"""Evaluation of a checkpoint on one split, shared by `uad.train` (after fitting) and `uad.eval`.

One pass over the split updates the model's metrics and the mean-trajectory baseline's, so the
baseline costs no extra rendering or image decoding.
"""

from __future__ import annotations

import json
from pathlib import Path

import lightning as L
from lightning.pytorch.utilities import rank_zero_only

from uad.lit import UADLitModule

MODEL_ROW = "UAD (ours)"
BASELINE_ROW = "Mean-trajectory baseline"


def fit_baseline(datamodule):
    """Per-command mean trajectory of the train split, from its targets alone (no images)."""
    from uad.metrics import MeanTrajectoryBaseline

    dataset = datamodule.dataset_fn(split=datamodule.splits["train"], labeler=None)
    traj, mask, command = dataset.trajectory_targets()  # (S, T, 2), (S, T), (S,)
    targets = {"gt_traj": traj, "gt_traj_mask": mask, "command": command}
    return MeanTrajectoryBaseline(num_steps=traj.shape[1]).fit([targets])


def run_evaluation(
    trainer: L.Trainer,
    lit: UADLitModule,
    datamodule,
    ckpt_path: str | None,
    split: str = "val",
    baseline: bool = True,
) -> dict:
    """Validate/test `lit` (weights from ckpt_path) on `split`; returns {row name: flat metrics}."""
    if baseline and lit.baseline is None:
        lit.baseline = fit_baseline(datamodule)
    stage = "test" if split == "test" else "val"
    run = trainer.test if stage == "test" else trainer.validate
    logged = run(lit, datamodule=datamodule, ckpt_path=ckpt_path, verbose=False)[0]
    rows = {MODEL_ROW: _strip(logged, f"{stage}/")}
    if lit.baseline is not None:
        rows[BASELINE_ROW] = _strip(logged, f"{stage}_baseline/")
    return rows


def _strip(logged: dict, prefix: str) -> dict:
    return {k[len(prefix) :]: float(v) for k, v in logged.items() if k.startswith(prefix)}


@rank_zero_only
def write_report(rows: dict, output_dir: str | Path, title: str, objectness_curves=None) -> str:
    """metrics.json + tables.md (+ the objectness PR/ROC figure) in output_dir; returns the Markdown."""

    output_dir = Path(output_dir)
    output_dir.mkdir(parents=True, exist_ok=True)
    (output_dir / "metrics.json").write_text(json.dumps(rows, indent=2, sort_keys=True))
    markdown = format_report(rows, title)
    (output_dir / "tables.md").write_text(markdown)
    if objectness_curves is not None:
        from uad.metrics import plot_objectness_curves

        plot_objectness_curves(objectness_curves, output_dir / "objectness_pr_roc.png", rows[MODEL_ROW])
    return markdown


def format_report(rows: dict, title: str) -> str:
    """The paper-layout tables of every protocol, the per-command table, and the objectness scores."""
    from uad.metrics.tables import command_table, protocol_tables

    model = rows[MODEL_ROW]
    objectness = [f"| {k} | {v:.4f} |" for k, v in sorted(model.items()) if "objectness/" in k]
    parts = [f"## {title}\n", protocol_tables(rows), "### Per command (NoAvg)\n", command_table(rows)]
    if objectness:
        parts += [
            "### Angular objectness (P_a vs Y_obj)\n",
            "| metric | value |\n|:---|---:|\n" + "\n".join(objectness) + "\n",
        ]
    return "\n".join(parts)
