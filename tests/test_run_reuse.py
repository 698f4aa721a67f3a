"""Run reuse: which configs are twins, and how a twin's results are taken over (uad.run_reuse)."""

import json
from pathlib import Path

from train_helpers import compose_cfg
from uad import run_reuse


def _key(*overrides, output_dir="/runs/a"):
    """The fingerprint of a job composed as the sweep composes it, run dir `output_dir`."""
    cfg = compose_cfg("train", ["experiment=synthetic", *overrides], Path(output_dir))
    return run_reuse.fingerprint(cfg, output_dir)


def test_the_full_method_of_two_tables_is_one_run_and_a_changed_result_key_is_not():
    """losses/all and dreaming/both are both the full method at CPU scale: one fingerprint, whatever
    the run names, output dirs, loggers and progress display; the seed or a result-changing value
    separate them."""
    key = _key("ablation=losses", "+rows/losses=all", "seed=1")
    cosmetic = ["logger=csv", "trainer.enable_progress_bar=false", "run_name=another", "tags=[x]"]
    assert _key("ablation=dreaming", "+rows/dreaming=both", "seed=1", *cosmetic, output_dir="/b/c") == key
    # a row that spells out a model default (detection_head.enabled: false) is the same model
    assert _key("ablation=detection_head", "+rows/detection_head=none", "seed=1") == key
    assert _key("ablation=losses", "+rows/losses=all", "seed=2") != key
    assert _key("ablation=losses", "+rows/losses=imi", "seed=1") != key
    assert _key("ablation=detection_head", "+rows/detection_head=head", "seed=1") != key
    assert _key("ablation=dreaming", "+rows/dreaming=both", "seed=1", "data.batch_size=4") != key


def test_a_dataset_key_at_its_default_or_missing_is_the_same_run():
    """A run from before `data.dataset.rig` existed (no such key) twins one that spells out its
    default; another rig, or another value of any dataset key, is another run."""
    cfg = compose_cfg("train", ["experiment=synthetic", "seed=1"], Path("/runs/a"))
    key = run_reuse.fingerprint(cfg, "/runs/a")
    older = run_reuse.fingerprint_config(cfg, "/runs/a")
    assert older["data"]["dataset"].get("rig") is None  # the default is not part of it
    del cfg.data.dataset.rig
    assert run_reuse.fingerprint(cfg, "/runs/a") == key
    assert _key("seed=1", "data.dataset.rig=stp3") != key
    assert _key("seed=1", "data.dataset.box_range=50.0") != key


def test_record_find_and_adopt_a_twin(tmp_path):
    index, source, job = tmp_path / "index", tmp_path / "run", tmp_path / "job"
    source.mkdir()
    assert run_reuse.find_twin(index, "k1") is None  # nothing recorded yet
    (source / "metrics.json").write_text(json.dumps({"rows": {"UAD (ours)": {"noavg/l2_avg": 1.5}}}))
    (source / "per_sample.npz").write_bytes(b"npz")
    (source / "train_terms.json").write_text("{}")
    run_reuse.record_run(index, "k1", source)
    assert run_reuse.find_twin(index, "k1") == source.resolve() and run_reuse.find_twin(index, "k2") is None
    record = json.loads((index / "k1.json").read_text())
    assert (
        record["commit"] == run_reuse.git_commit()
        and json.loads((source / "run_key.json").read_text()) == record
    )
    report = run_reuse.adopt(source, job, "k1")
    assert report["rows"]["UAD (ours)"]["noavg/l2_avg"] == 1.5
    assert sorted(p.name for p in job.iterdir()) == [
        "metrics.json",
        "per_sample.npz",
        "reused.json",
        "train_terms.json",
    ]
    note = json.loads((job / "reused.json").read_text())
    assert note["source"] == str(source.resolve()) and note["source_commit"] == record["commit"]
    # same_code: a twin from another commit is not reused; a twin whose files are gone is stale
    record["commit"] = "0" * 40
    (index / "k1.json").write_text(json.dumps(record))
    assert run_reuse.find_twin(index, "k1", same_code=True) is None
    assert run_reuse.find_twin(index, "k1") == source.resolve()
    # same_machine (the default): a twin trained on another CPU model is not reused
    assert record["cpu"]
    (index / "k1.json").write_text(json.dumps({**record, "cpu": "another CPU"}))
    assert run_reuse.find_twin(index, "k1") is None
    assert run_reuse.find_twin(index, "k1", same_machine=False) == source.resolve()
    (source / "metrics.json").unlink()
    assert run_reuse.find_twin(index, "k1") is None


def test_only_the_launching_process_looks_for_twins(monkeypatch):
    monkeypatch.delenv("LOCAL_RANK", raising=False)
    monkeypatch.delenv("NODE_RANK", raising=False)
    assert run_reuse.is_launching_process()
    monkeypatch.setenv("LOCAL_RANK", "1")
    assert not run_reuse.is_launching_process()


def test_an_index_written_by_older_code_still_finds_its_twin(tmp_path):
    """A run indexed under a key computed by older code (here: any other key) is found by recomputing
    its config's fingerprint; a spelt-out model default, as a newly added field is, changes nothing."""
    from omegaconf import OmegaConf

    index, run = tmp_path / "index", tmp_path / "run"
    cfg = compose_cfg("train", ["experiment=synthetic", "seed=1"], run)
    run.mkdir()
    OmegaConf.save(cfg, run / "config_resolved.yaml")
    (run / "metrics.json").write_text("{}")
    run_reuse.record_run(index, "written-by-older-code", run)
    key = run_reuse.fingerprint(cfg, run)
    assert key != "written-by-older-code" and run_reuse.find_twin(index, key) == run.resolve()
    assert _key("seed=1", "model.planner.prior=null", output_dir=str(tmp_path / "x")) == _key(
        "seed=1", output_dir=str(tmp_path / "y")
    )
    assert run_reuse.find_twin(index, _key("seed=2")) is None


def test_an_indexed_run_whose_config_this_code_cannot_read_is_skipped(tmp_path):
    """A run of newer (or older) code with a model key this code does not know is no twin, and does
    not stop the search for one: the twin indexed beside it is still found."""
    from omegaconf import OmegaConf

    index = tmp_path / "index"
    for name, extra in (("newer", {"augment": {"key_from_newer_code": 1.0}}), ("twin", {})):
        run = tmp_path / name
        run.mkdir()
        cfg = compose_cfg("train", ["experiment=synthetic", "seed=1"], run)
        OmegaConf.set_struct(cfg, False)
        cfg = OmegaConf.merge(cfg, {"model": extra})
        OmegaConf.save(cfg, run / "config_resolved.yaml")
        (run / "metrics.json").write_text("{}")
        run_reuse.record_run(index, f"old-key-{name}", run)
    twin = tmp_path / "twin"
    key = run_reuse.fingerprint(OmegaConf.load(twin / "config_resolved.yaml"), twin)
    assert run_reuse.find_twin(index, key) == twin.resolve()
    assert run_reuse.find_twin(index, _key("seed=2")) is None
