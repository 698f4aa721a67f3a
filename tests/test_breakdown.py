"""The braking breakdown (`uad.metrics.FlagBreakdown`): NoAvg on flagged vs other samples, hand-made."""

from __future__ import annotations

import pytest
import torch

from uad.metrics import FlagBreakdown, PlanningMetrics, flags_of


def _batch() -> tuple[torch.Tensor, dict]:
    """3 samples whose GT stands still at the origin; plans off by 5 m, 0 m and 1 m at every step.
    Sample 0 (the braking one) has an obstacle under its 3 s box: cell (row 109, col 106), centre
    (x 3.25, y 4.75), inside the 4.084 x 1.85 m box centred 0.5 m ahead of (3, 4); not under the GT's."""
    offsets = torch.tensor([[3.0, 4.0], [0.0, 0.0], [0.6, 0.8]])
    pred = offsets[:, None, :].repeat(1, 6, 1)  # (3, 6, 2)
    occupancy = torch.zeros(3, 6, 200, 200, dtype=torch.bool)
    occupancy[0, 5, 109, 106] = True
    batch = {
        "gt_traj": torch.zeros(3, 6, 2),
        "gt_traj_mask": torch.ones(3, 6),
        "occupancy": occupancy,
        "command": torch.tensor([2, 2, 2]),
        "meta": [{"braking": True}, {"braking": False}, {"braking": False}],
    }
    return pred, batch


def test_breakdown_on_a_hand_made_batch():
    pred, batch = _batch()
    flags = flags_of(batch, "braking")
    assert flags.tolist() == [True, False, False]
    metric = FlagBreakdown("braking")
    metric.update(pred, batch, flags)
    out = metric.compute()
    assert out["braking/noavg/n"] == 1 and out["not_braking/noavg/n"] == 2
    assert out["braking/noavg/l2_avg"] == pytest.approx(5.0) and out[
        "not_braking/noavg/l2_avg"
    ] == pytest.approx(0.5)
    assert [out[f"braking/noavg/col_{h}"] for h in ("1s", "2s", "3s")] == [0.0, 0.0, 100.0]
    assert out["braking/noavg/col_avg"] == pytest.approx(100 / 3) and out["not_braking/noavg/col_avg"] == 0.0


def test_breakdown_sums_over_batches_and_matches_planning_metrics_on_each_subset():
    pred, batch = _batch()
    flags = flags_of(batch, "braking")
    split = FlagBreakdown("braking")
    for idx in ([0], [1, 2]):  # one sample, then two: the states are sums
        part = {k: v[idx] for k, v in batch.items() if torch.is_tensor(v)}
        split.update(pred[idx], part, flags[idx])
    whole = FlagBreakdown("braking")
    whole.update(pred, batch, flags)
    assert split.compute() == whole.compute()
    for group, idx in (("braking", [0]), ("not_braking", [1, 2])):
        reference = PlanningMetrics(protocols=("uniad",), by_command=False)
        reference.update(pred[idx], {k: v[idx] for k, v in batch.items() if torch.is_tensor(v)})
        for key, value in reference.compute().items():
            assert whole.compute()[f"{group}/{key}"] == pytest.approx(value), key


def test_samples_without_the_flag_give_none_and_bad_shapes_are_named():
    pred, batch = _batch()
    assert flags_of({**batch, "meta": [{"braking": True}, {}, {"braking": False}]}, "braking") is None
    assert flags_of({k: v for k, v in batch.items() if k != "meta"}, "braking") is None
    with pytest.raises(ValueError, match=r"flags 'braking' have shape \(2,\), expected \(3,\)"):
        FlagBreakdown("braking").update(pred, batch, torch.tensor([True, False]))
