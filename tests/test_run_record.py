"""Run records (uad.run_record): every run says what ran, where, on which code and with what result."""

import json

import pytest

from uad import run_record


def test_a_record_names_the_command_the_code_the_machine_and_the_metrics(tmp_path):
    path = run_record.write_record(tmp_path, "train", {"noavg/l2_avg": 1.25}, seed=3, budget={"steps": 10})
    record = json.loads(path.read_text())
    assert path == tmp_path / "record.json"
    assert record["kind"] == "train" and record["seed"] == 3 and record["budget"] == {"steps": 10}
    assert record["metrics"] == {"noavg/l2_avg": 1.25}
    assert len(record["commit"]) == 40 and isinstance(record["dirty"], bool)  # the repo is a git checkout
    machine = record["machine"]
    assert machine["cpu"] == run_record.cpu_model() and machine["cores"] >= 1 and machine["torch"]
    assert run_record.read_record(tmp_path) == record


def test_bad_records_are_named(tmp_path):
    with pytest.raises(ValueError, match="kind must be one of"):
        run_record.write_record(tmp_path, "sweep", {})
    with pytest.raises(FileNotFoundError, match="does not exist"):
        run_record.read_record(tmp_path / "nowhere")
    (tmp_path / "record.json").write_text(json.dumps({"kind": "lunch"}))
    with pytest.raises(ValueError, match="has kind 'lunch'"):
        run_record.read_record(tmp_path)
