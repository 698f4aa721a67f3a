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


def test_the_cpu_is_named_with_its_family_model_and_stepping():
    """Hosts that show one anonymised name ("AMD EPYC") for two CPU generations train differently:
    the record and the reuse index must tell them apart."""
    zen = "processor\t: 0\nmodel name\t: AMD EPYC\ncpu family\t: {}\nmodel\t\t: {}\nstepping\t: 1\n"
    older, newer = run_record.cpu_model(zen.format(25, 17)), run_record.cpu_model(zen.format(26, 2))
    assert newer == "AMD EPYC (cpu family 26, model 2, stepping 1)" and older != newer
    second = zen.format(26, 2) + "\nprocessor\t: 1\nmodel name\t: Other\n"
    assert run_record.cpu_model(second) == newer  # the first processor's fields
    assert run_record.cpu_model("model name\t: Apple M3\n") == "Apple M3"  # no numbers to add
