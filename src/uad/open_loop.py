"""Open-loop evaluation of a checkpoint on one split: the library behind `uad.eval` (the `eval.py`
command) and `uad.train` (after fitting); the closed loop is `uad.closed_loop`.

One pass over the split updates the model's metrics and every non-visual baseline's (`uad.baselines`,
fitted once per run on the train split's planning inputs, no pixels), so the baselines cost no extra
rendering or image decoding. Each report sets the model beside the baseline that reads exactly its
non-camera inputs (DESIGN.md §8): a win over that row must come from the cameras.

metrics.json layout (`Evaluation.to_json`; `read_metrics` also reads the older {row: metrics} files):

    rows                 {row title: flat metrics}, in table order: "UAD (ours)", then each baseline
    model_row            "UAD (ours)"
    input_setting        the model's `UADConfig.input_setting()` (strict | paper | ego | ego-no-can-bus)
    non_camera_inputs    the batch keys besides the cameras that the model reads
    same_input_baseline  name of the baseline reading exactly those keys (`uad.baselines`)
    same_input_row       its row title, null when that baseline was not evaluated
    baselines            {name: {"title", "reads"}} of the evaluated baselines

Beside it, `per_sample.npz` (`uad.metrics.per_sample`): every sample's NoAvg L2 and box collision per
step for the model ("model") and each baseline (by name), keyed by sample token, so that two runs can
be compared on the same samples (`scripts/make_tables.py`'s paired differences).
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import lightning as L
from lightning.pytorch.utilities import rank_zero_info, rank_zero_only

from uad.baselines import BASELINES, baseline_names, fit_baselines, same_input_baseline
from uad.lit import UADLitModule

MODEL_ROW = "UAD (ours)"


@dataclass
class Evaluation:
    rows: dict[str, dict]  # row title -> flat metrics, the model first
    input_setting: str | None = None
    non_camera_inputs: tuple[str, ...] = ()
    same_input_baseline: str | None = None
    baselines: dict[str, str] = field(default_factory=dict)  # evaluated baseline name -> row title
    per_sample: dict | None = None  # uad.metrics.per_sample layout (not part of metrics.json)

    @property
    def same_input_row(self) -> str | None:
        return self.baselines.get(self.same_input_baseline)

    def record_metrics(self) -> dict:
        """The flat metrics a run record keeps: the model's, `same_input_baseline/<k>` (the row that
        reads the model's own non-camera inputs) and `baseline/<name>/<k>` of every evaluated baseline."""
        metrics = dict(self.rows[MODEL_ROW])
        if self.same_input_row is not None:
            metrics.update({f"same_input_baseline/{k}": v for k, v in self.rows[self.same_input_row].items()})
        for name, title in self.baselines.items():
            metrics.update({f"baseline/{name}/{k}": v for k, v in self.rows[title].items()})
        return metrics

    def to_json(self) -> dict:
        return {
            "rows": {row: dict(sorted(metrics.items())) for row, metrics in self.rows.items()},
            "model_row": MODEL_ROW,
            "input_setting": self.input_setting,
            "non_camera_inputs": list(self.non_camera_inputs),
            "same_input_baseline": self.same_input_baseline,
            "same_input_row": self.same_input_row,
            "baselines": {
                n: {"title": t, "reads": list(BASELINES[n].reads)} for n, t in self.baselines.items()
            },
        }

    @classmethod
    def from_json(cls, data: dict) -> Evaluation:
        if "rows" not in data:  # before the baselines package: the rows themselves, one baseline
            return cls(rows=dict(data))
        return cls(
            rows=data["rows"],
            input_setting=data.get("input_setting"),
            non_camera_inputs=tuple(data.get("non_camera_inputs") or ()),
            same_input_baseline=data.get("same_input_baseline"),
            baselines={n: b["title"] for n, b in (data.get("baselines") or {}).items()},
        )


def read_metrics(path: str | Path) -> Evaluation:
    return Evaluation.from_json(json.loads(Path(path).read_text()))


def fit_train_baselines(datamodule, names, seed: int = 0) -> dict:
    """{name: baseline} fitted on the train split's planning inputs (no images), timed in the log."""
    start = time.perf_counter()
    inputs = datamodule.dataset("train").planning_inputs()
    loaded, cpu = time.perf_counter(), time.process_time()
    baselines = fit_baselines(inputs, names, seed)
    rank_zero_info(
        f"baselines {list(names)}: planning inputs of {len(inputs['command'])} train samples in "
        f"{loaded - start:.1f} s, fitted in {time.perf_counter() - loaded:.1f} s "
        f"({time.process_time() - cpu:.1f} s of CPU)"
    )
    return baselines


def run_evaluation(
    trainer: L.Trainer,
    lit: UADLitModule,
    datamodule,
    ckpt_path: str | None,
    split: str = "val",
    baselines=True,
    seed: int = 0,
) -> Evaluation:
    """Validate/test `lit` (weights from ckpt_path) on `split` beside the `baselines` (names, or the
    config's true / false); baselines already set on `lit` with the same names are not refitted."""
    names = baseline_names(baselines, lit.model.config.non_camera_inputs())
    if tuple(lit.baselines) != names:
        lit.set_baselines(fit_train_baselines(datamodule, names, seed) if names else {})
    stage = "test" if split == "test" else "val"
    run = trainer.test if stage == "test" else trainer.validate
    run(lit, datamodule=datamodule, ckpt_path=ckpt_path, verbose=False)
    results = lit.results[stage]
    titles = {name: BASELINES[name].title for name in names}
    rows = {MODEL_ROW: results["model"], **{titles[n]: results[n] for n in names}}
    config = lit.model.config
    reads = config.non_camera_inputs()
    return Evaluation(
        rows, config.input_setting(), reads, same_input_baseline(reads), titles, lit.per_sample.get(stage)
    )


@rank_zero_only
def write_report(evaluation: Evaluation, output_dir: str | Path, title: str, objectness_curves=None) -> str:
    """metrics.json + per_sample.npz + tables.md (+ the objectness PR/ROC figure) in output_dir;
    returns the Markdown."""
    from uad.metrics import per_sample

    output_dir = Path(output_dir)
    output_dir.mkdir(parents=True, exist_ok=True)
    (output_dir / "metrics.json").write_text(json.dumps(evaluation.to_json(), indent=2))
    if evaluation.per_sample is not None:
        per_sample.save(evaluation.per_sample, output_dir / "per_sample.npz")
    markdown = format_report(evaluation, title)
    (output_dir / "tables.md").write_text(markdown)
    if objectness_curves is not None:
        from uad.metrics import plot_objectness_curves

        plot_objectness_curves(
            objectness_curves, output_dir / "objectness_pr_roc.png", evaluation.rows[MODEL_ROW]
        )
    return markdown


def format_report(evaluation: Evaluation, title: str) -> str:
    """Inputs of every row, the paper-layout tables of every protocol, the per-command table, the braking
    breakdown, the model against its same-input baseline, and the objectness scores."""
    from uad.metrics.tables import braking_table, command_table, comparison_table, protocol_tables

    rows = evaluation.rows
    model = rows[MODEL_ROW]
    parts = [f"## {title}\n", inputs_table(evaluation), protocol_tables(rows)]
    parts += ["### Per command (NoAvg)\n", command_table(rows)]
    braking = braking_table(rows)
    if braking:
        parts += ["### Where the expert brakes for an obstacle (NoAvg)\n", braking]
    same = evaluation.same_input_row
    if same is not None:
        reads = ", ".join(BASELINES[evaluation.same_input_baseline].reads)
        parts += [
            f"### UAD vs the baseline with the same non-camera inputs ({same}, reads {reads})\n",
            "NoAvg, UAD minus the baseline: negative = UAD is better.\n",
            comparison_table(model, rows[same]),
        ]
    objectness = [f"| {k} | {v:.4f} |" for k, v in sorted(model.items()) if "objectness/" in k]
    if objectness:
        parts += [
            "### Angular objectness (P_a vs Y_obj)\n",
            "| metric | value |\n|:---|---:|\n" + "\n".join(objectness) + "\n",
        ]
    return "\n".join(parts)


def inputs_table(evaluation: Evaluation) -> str:
    """What each row reads: the cameras must explain any lead of the model over its same-input row."""
    setting = f" (input setting `{evaluation.input_setting}`)" if evaluation.input_setting else ""
    lines = ["| Row | reads | |", "|:---|:---|:---|"]
    lines.append(f"| {MODEL_ROW} | cameras, {', '.join(evaluation.non_camera_inputs)}{setting} | |")
    for name, title in evaluation.baselines.items():
        cls = BASELINES[name]
        note = "same non-camera inputs as the model" if name == evaluation.same_input_baseline else ""
        text = "; ".join(filter(None, (cls.description, note)))
        lines.append(f"| {title} | {', '.join(cls.reads)} | {text} |")
    return "\n".join(lines) + "\n"
