"""Not available is not zero: collision and intersection need ground truth (occupancy, road boundary)
that a raw log lacks (`meta["ground_truth"] = False`); there they are null in metrics.json and "n/a" in
the tables, while the town and nuScenes still measure them. One test per source, on the same metric code
the evaluation runs."""

from __future__ import annotations

import json
import math
import warnings

import pytest
import torch

from uad.ablations.jobs import Job
from uad.ablations.paired import paired_difference, seed_values
from uad.ablations.seeds import mean_over_seeds
from uad.data.batch import collate
from uad.metrics import PlanningMetrics, command_table, comparison_table, latex_table, protocol_tables
from uad.metrics import per_sample as ps
from uad.open_loop import MODEL_ROW, Evaluation, write_report

SIZE = (48, 80)
GT_KEYS = ("col", "col_point", "int")  # quantities that read occupancy or the road boundary


def _batch(n: int = 4, meta=None) -> dict:
    """n samples driving straight ahead at 2.5 m a step, a row of parked cars 3-5 m to the right
    (0-20 m ahead) and a boundary line 3.05 m to the right, which the GT plan never touches."""
    gt = torch.zeros(n, 6, 2)
    gt[..., 1] = 2.5 * torch.arange(1, 7)
    occ = torch.zeros(n, 6, 200, 200, dtype=torch.bool)
    occ[:, :, 100:140, 106:110] = True  # y = 0.25 .. 19.75 m, x = 3.25 .. 4.75 m
    boundary = torch.zeros(n, 1000, 1000, dtype=torch.bool)
    boundary[:, :, 530] = True  # x = 3.05 m
    command = torch.tensor([2, 0, 2, 1])[:n]
    batch = dict(gt_traj=gt, gt_traj_mask=torch.ones(n, 6), occupancy=occ, drivable_boundary=boundary)
    return {**batch, "command": command, "meta": meta if meta is not None else [{} for _ in range(n)]}


def _pred(n: int = 4) -> torch.Tensor:
    """The GT plans moved right: samples 0, 2 and 3 into the parked cars and across the line, 1 not."""
    return _batch(n)["gt_traj"] + torch.tensor([[3.0, 0.0], [2.0, 0.0], [3.5, 0.0], [3.0, 0.0]])[:n, None]


def _metrics(pred, batch) -> dict:
    metric = PlanningMetrics()
    metric.update(pred, batch)
    return metric.compute()


def _gt_keys(result: dict) -> list[str]:
    return [k for k in result if k.rsplit("/", 1)[-1].split("_")[0] in ("col", "int")]


def test_collision_counts_only_samples_with_ground_truth_and_is_none_without_any():
    pred, flagged = _pred(), [{}, {"ground_truth": False}, {"ground_truth": True}, {"ground_truth": False}]
    mixed = _metrics(pred, _batch(meta=flagged))
    keep = [0, 2]
    subset = {k: v[keep] for k, v in _batch().items() if k != "meta"}
    only = _metrics(pred[keep], {**subset, "meta": [{}, {}]})
    every = _metrics(pred, _batch())
    for key in _gt_keys(mixed):
        if not key.startswith(("left/", "right/")):  # those groups' only samples have no ground truth
            assert mixed[key] == only[key] or (math.isnan(mixed[key]) and math.isnan(only[key])), key
    assert mixed["noavg/col_avg"] == 100.0 and mixed["bevplanner/int_avg"] == 100.0  # samples 0 and 2
    assert every["noavg/col_avg"] == 75.0
    assert mixed["noavg/l2_avg"] == every["noavg/l2_avg"] and mixed["noavg/n"] == 4  # L2: every sample
    assert mixed["bevplanner/n_int"] == 2
    assert mixed["right/noavg/col_avg"] is None and mixed["left/bevplanner/int_avg"] is None

    none = _metrics(pred, _batch(meta=[{"ground_truth": False}] * 4))
    keys = _gt_keys(none)
    assert len(keys) == 4 * (3 * 4 * 2 + 4)  # 4 groups x (3 protocols x col, col_point + int) x 4 cells
    assert all(none[k] is None for k in keys), [k for k in keys if none[k] is not None]
    assert none["noavg/l2_avg"] == every["noavg/l2_avg"] and none["bevplanner/n_int"] == 0.0


def test_reports_print_n_a_and_metrics_json_writes_null(tmp_path):
    none = _metrics(_pred(), _batch(meta=[{"ground_truth": False}] * 4))
    every = _metrics(_pred(), _batch())
    evaluation = Evaluation(rows={MODEL_ROW: none, "Mean trajectory": every})
    markdown = write_report(evaluation, tmp_path, "raw log")
    saved = json.loads((tmp_path / "metrics.json").read_text())["rows"][MODEL_ROW]
    assert saved["noavg/col_avg"] is None and saved["bevplanner/int_1s"] is None
    assert saved["noavg/l2_avg"] == pytest.approx(none["noavg/l2_avg"])
    assert (tmp_path / "tables.md").read_text() == markdown
    ours = [ln for ln in protocol_tables({MODEL_ROW: none}).splitlines() if ln.startswith(f"| {MODEL_ROW}")]
    for line in ours:  # 4 L2 cells, then 4 collision and 4 intersection cells, all n/a
        cells = [c.strip() for c in line.strip("|").split("|")][1:]
        assert len(cells) == 12 and cells[4:] == ["n/a"] * 8 and all(c[0].isdigit() for c in cells[:4]), line
    assert len(ours) == 3
    assert f"{none['noavg/l2_avg']:.2f} | n/a |" in command_table({MODEL_ROW: none})
    assert "ΔCol. Avg (%) | n/a |" in comparison_table(none, every)
    assert "n/a" in latex_table({MODEL_ROW: none, "other": every}) and "n/a" not in protocol_tables(
        {"other": every}
    )


def test_a_seed_without_ground_truth_makes_the_ablation_cell_n_a():
    none = _metrics(_pred(), _batch(meta=[{"ground_truth": False}] * 4))
    cells = mean_over_seeds([none, _metrics(_pred(), _batch())])
    assert cells["noavg/col_avg"] is None and cells["noavg/l2_avg"] == pytest.approx(none["noavg/l2_avg"])


def test_per_sample_records_the_flag_and_no_collision_difference_is_made_without_it(tmp_path):
    jobs = []
    for name, flags in (("some", [True, False, False, False]), ("none", [False] * 4)):
        recorder = ps.PerSampleRecorder()
        batch = _batch(meta=[{"token": f"s{i}", "ground_truth": g} for i, g in enumerate(flags)])
        recorder.add_samples(batch)
        recorder.add(ps.MODEL, _pred(), batch)
        (tmp_path / name).mkdir()
        ps.save(recorder.result(), tmp_path / name / "per_sample.npz")
        jobs.append(Job(tmp_path / name, "row", 1, Evaluation(rows={MODEL_ROW: {}})))
    assert jobs[0].per_sample["ground_truth"].tolist() == [1, 0, 0, 0]
    assert len(seed_values(jobs[:1], "col")[1][0]) == 1 and len(seed_values(jobs[:1], "l2")[1][0]) == 4
    values = seed_values(jobs[1:], "col")
    assert paired_difference(values, values) is None  # "not measured", not a difference of 0


def test_raw_log_collision_is_n_a_where_nuscenes_measures_it(nuscenes_root, tmp_path):
    """scene-0061 of the nuScenes fixture (a car 10 m ahead) read both ways, with a plan into the car."""
    from uad.data.nuscenes import NuScenesDataset
    from uad.data.raw_log import RawLogDataset
    from uad.data.raw_log.export_nuscenes import export_nuscenes

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        export_nuscenes(nuscenes_root, "v1.0-mini", tmp_path, scenes=["scene-0061"])
    nus = NuScenesDataset(nuscenes_root, "v1.0-mini", "train", image_size=SIZE)
    raw = RawLogDataset(tmp_path, "train", image_size=SIZE)
    nus_batch = collate([nus[nus.locate("scene-0061", k)] for k in range(3)])
    raw_batch = collate([raw[k] for k in range(3)])
    into_the_car = nus_batch["gt_traj"] + torch.tensor([0.0, 10.0])
    measured, missing = _metrics(into_the_car, nus_batch), _metrics(into_the_car, raw_batch)
    assert measured["noavg/col_avg"] > 50 and isinstance(measured["bevplanner/int_avg"], float)
    # every collision / intersection cell is null, but for the commands no sample has (NaN, as always)
    assert [k for k in _gt_keys(missing) if missing[k] is not None and not math.isnan(missing[k])] == []
    assert missing["noavg/col_avg"] is None and missing["straight/bevplanner/int_avg"] is None
    assert missing["noavg/l2_avg"] == pytest.approx(measured["noavg/l2_avg"], abs=1e-4)


def test_synthetic_town_still_measures_collision_and_intersection():
    from uad.data.synthetic import SyntheticTownDataset

    town = SyntheticTownDataset("val", image_size=SIZE, num_scenes={"val": 1})
    batch = collate([town.annotations(i, rasters=True) for i in (0, 1)])
    result = _metrics(torch.zeros_like(batch["gt_traj"]), batch)
    assert all(isinstance(result[k], float) for k in _gt_keys(result)) and "bevplanner/int_avg" in result
