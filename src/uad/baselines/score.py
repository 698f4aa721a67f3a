"""Score non-visual baselines on a split without rendering a pixel (no model, no checkpoint).

What every camera model has to beat, from simulation and occupancy alone: the synthetic town's
`annotations(i, rasters=True)` carry everything the metrics read (trajectory, command, ego state,
occupancy, road boundary, the braking flag), so a split scores in a few minutes on a CPU.

    from uad.baselines.score import town_rows
    from uad.metrics import braking_table, command_table, protocol_tables
    rows = town_rows(split="val", seed=42)   # experiment=synthetic's splits and seed
    print(protocol_tables(rows), command_table(rows), braking_table(rows))

`budget_rows` fits the learned baselines with fewer samples (steps x batch), e.g. the budget a model
trains with, so "the cameras beat ego state" can also be asked at equal training data
(`scripts/baseline_budget.py`).
"""

from __future__ import annotations

from collections.abc import Iterable

from uad.baselines import BASELINES, fit_baselines
from uad.data.batch import collate
from uad.metrics import FlagBreakdown, PlanningMetrics, flags_of


def score_rows(baselines: dict, batches: Iterable[dict], protocols=("uniad", "temavg", "bevplanner")) -> dict:
    """{row title: flat metrics} of fitted baselines over batches with the metrics' GT keys, as the
    evaluation pass computes them (every protocol per command, plus the braking split when flagged)."""
    planning = {name: PlanningMetrics(protocols=protocols) for name in baselines}
    braking = {name: FlagBreakdown("braking") for name in baselines}
    for batch in batches:
        flags = flags_of(batch, "braking")
        for name, baseline in baselines.items():
            pred = baseline.predict({k: batch[k] for k in baseline.reads})
            planning[name].update(pred, batch)
            if flags is not None:
                braking[name].update(pred, batch, flags)
    rows = {}
    for name in baselines:
        rows[BASELINES[name].title] = planning[name].compute()
        if braking[name].update_count:
            rows[BASELINES[name].title].update(braking[name].compute())
    return rows


def town_rows(
    split: str = "val",
    names: Iterable[str] | None = None,
    seed: int = 0,
    batch_size: int = 16,
    protocols=("uniad", "temavg", "bevplanner"),
    **dataset,
) -> dict:
    """Fit `names` on the synthetic town's train split, score them on `split` (both simulated, not
    rendered); `dataset` kwargs go to `SyntheticTownDataset` (e.g. num_scenes, queue_length).
    Costs the scenes' simulation (about 0.3 s each) and the rasters (about 0.3 s a sample)."""
    from uad.data.synthetic import SyntheticTownDataset

    baselines = fit_baselines(SyntheticTownDataset("train", **dataset).planning_inputs(), names, seed)
    return score_rows(baselines, town_batches(split, batch_size, **dataset), protocols)


def town_batches(split: str = "val", batch_size: int = 16, **dataset):
    """Collated batches of a town split's annotations with rasters (no pixels), in sample order."""
    from uad.data.synthetic import SyntheticTownDataset

    evaluated = SyntheticTownDataset(split, **dataset)
    for s in range(0, len(evaluated), batch_size):
        yield collate(
            [evaluated.annotations(i, rasters=True) for i in range(s, min(s + batch_size, len(evaluated)))]
        )


def budget_rows(
    budgets: Iterable[tuple[int, int]],
    names: Iterable[str] = ("ego_motion_mlp", "ego_state_mlp"),
    seed: int = 0,
    split: str = "val",
    **dataset,
) -> dict:
    """{(name, steps, batch): flat metrics}: each learned baseline fitted with `steps` steps of `batch`
    samples (the default is 3,000 x 256) on the town's train split, scored on `split`."""
    from uad.data.synthetic import SyntheticTownDataset

    inputs = SyntheticTownDataset("train", **dataset).planning_inputs()
    batches = list(town_batches(split, **dataset))  # rasters once, shared by every budget
    fitted = {}
    for name in names:
        for steps, batch in budgets:
            baseline = BASELINES[name]()
            baseline.steps, baseline.batch_size = int(steps), int(batch)
            fitted[(name, steps, batch)] = baseline.fit(inputs, seed=seed)
    rows = {}
    for key, baseline in fitted.items():
        rows[key] = score_rows({key[0]: baseline}, batches)[BASELINES[key[0]].title]
    return rows
