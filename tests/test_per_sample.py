"""Per-sample evaluation output: it reproduces the NoAvg numbers, survives a file round trip, and the
DDP merge keeps one record per token."""

import numpy as np
import pytest
import torch

from test_metrics_wrappers import DATA_SRC
from uad.metrics import PlanningMetrics
from uad.metrics import per_sample as ps


def _batches():
    ns: dict = {}
    exec(DATA_SRC, ns)
    out = []
    for i, (pred, batch, _, _) in enumerate(ns["make_batches"]()):
        n = pred.shape[0]
        batch["meta"] = [{"token": f"s{i}-{j}", "braking": (i + j) % 2 == 0} for j in range(n)]
        out.append((pred, batch))
    return out


def _record(batches) -> ps.PerSampleRecorder:
    recorder = ps.PerSampleRecorder()
    for pred, batch in batches:
        recorder.add_samples(batch)
        recorder.add(ps.MODEL, pred, batch)
        recorder.add("zero", torch.zeros_like(pred), batch)
    return recorder


def test_per_sample_values_average_to_the_noavg_metrics():
    batches = _batches()
    result = _record(batches).result()
    for row, make in ((ps.MODEL, lambda p: p), ("zero", torch.zeros_like)):
        metric = PlanningMetrics(protocols=("uniad",))
        for pred, batch in batches:
            metric.update(make(pred), batch)
        noavg = metric.compute()
        record = result["rows"][row]
        assert record["l2"].shape == (12, 6) and record["col"].dtype == bool
        assert ps.sample_values(record, "l2").mean() == pytest.approx(noavg["noavg/l2_avg"], abs=1e-6)
        assert ps.sample_values(record, "col").mean() == pytest.approx(noavg["noavg/col_avg"], abs=1e-9)
        assert ps.sample_values(record, "l2_3s").mean() == pytest.approx(noavg["noavg/l2_3s"], abs=1e-6)
        # per command: the samples of that command
        left = result["command"] == 1
        assert ps.sample_values(record, "l2")[left].mean() == pytest.approx(
            noavg["left/noavg/l2_avg"], abs=1e-6
        )
    assert result["rows"][ps.MODEL]["col"].any()  # collisions counted, GT-colliding steps excluded
    assert result["braking"].tolist()[:3] == [1, 0, 1] and result["token"][3] == "s1-0"


def test_file_round_trip_and_merge_keeps_the_first_record_of_a_token(tmp_path):
    batches = _batches()
    first = _record(batches[:3]).result()
    second = _record(batches[2:]).result()  # batch 2 on both "ranks", as a padded DistributedSampler does
    merged = ps.merge([first, second])
    whole = _record(batches).result()
    assert merged["token"].tolist() == whole["token"].tolist()
    for row in (ps.MODEL, "zero"):
        for q in ("l2", "col"):
            assert np.array_equal(merged["rows"][row][q], whole["rows"][row][q])
    ps.save(merged, tmp_path / "per_sample.npz")
    loaded = ps.load(tmp_path / "per_sample.npz")
    assert loaded["token"].tolist() == whole["token"].tolist() and list(loaded["rows"]) == [ps.MODEL, "zero"]
    assert np.array_equal(loaded["rows"][ps.MODEL]["l2"], whole["rows"][ps.MODEL]["l2"])
    assert np.array_equal(loaded["command"], whole["command"])
    with pytest.raises(ValueError, match="unknown per-sample metric 'l2_4s'"):
        ps.sample_values(loaded["rows"][ps.MODEL], "l2_4s")
