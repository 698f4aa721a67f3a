"""The sharded, resumable pseudo-labelling job on the tiny GroundingDINO of test_labels_cache: real
2-process DDP (gloo), a real SIGKILL and resume, every bad-shard error, merging caches of several jobs.

Exact equality across processes needs the same CPU thread count in each (float reductions change with
it), so every run here uses one thread and one sample per forward."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from hydra import compose, initialize_config_dir

import test_labels_cache
from label_rig import RigDataset
from test_labels_cache import ROOT, conf_dir, entry, overrides
from uad.labels.cache import RoiCache, RoiCacheError, merge_caches
from uad.labels.cached import CachedRois
from uad.pseudo_labels.data import pending_indices
from uad.pseudo_labels.job import run

tiny_gdino = test_labels_cache.tiny_gdino  # the module fixture: a GroundingDINO built offline, reused
SAMPLES = 6
ENV = {
    **os.environ,
    "OMP_NUM_THREADS": "1",
    "PYTHONUNBUFFERED": "1",
    "PYTHONPATH": f"{ROOT / 'tests'}{os.pathsep}{os.environ.get('PYTHONPATH', '')}",
}


def job_overrides(model: Path, cache_dir: Path, *more) -> list[str]:
    extra = (
        conf_dir(cache_dir.parent) if not (cache_dir.parent / "conf").exists() else cache_dir.parent / "conf"
    )
    return overrides(model, cache_dir, extra, f"data.dataset.num_samples={SAMPLES}", "batch_size=1", *more)


def run_in_process(args: list[str]) -> dict:
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # as the subprocesses (OMP_NUM_THREADS=1)
    try:
        with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
            return run(compose("pseudo_labels", overrides=args))
    finally:
        torch.set_num_threads(threads)


def script(args: list[str]) -> list[str]:
    return [sys.executable, str(ROOT / "scripts" / "pseudo_labels.py"), *args]


def contents(root: Path) -> dict:
    cache = RoiCache.open(root)
    return {token: cache.read_normalized(token) for token in sorted(cache.index)}


def assert_same_cache(a: Path, b: Path) -> None:
    left, right = contents(a), contents(b)
    assert list(left) == list(right) and len(left) == SAMPLES
    for token in left:
        for key in left[token]:
            assert torch.equal(left[token][key], right[token][key]), (token, key)


def writers(root: Path) -> list[dict]:
    return [json.loads(p.read_text()) for p in sorted((root / "shards").glob("*.json"))]


@pytest.fixture(scope="module")
def reference(tiny_gdino, tmp_path_factory) -> Path:
    """An uninterrupted one-process run over the split."""
    cache_dir = tmp_path_factory.mktemp("reference") / "cache"
    stats = run_in_process(job_overrides(tiny_gdino, cache_dir, "shard_size=4"))
    assert (stats["samples"], stats["images"], stats["skipped"], stats["in_cache"]) == (
        SAMPLES,
        36,
        0,
        SAMPLES,
    )
    return cache_dir


@pytest.mark.slow
def test_two_gloo_processes_write_exactly_the_one_process_cache(tiny_gdino, reference, tmp_path):
    cache_dir = tmp_path / "cache"
    args = job_overrides(tiny_gdino, cache_dir, "trainer=ddp_sim", "shard_size=2")
    result = subprocess.run(script(args), cwd=tmp_path, env=ENV, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    shards = writers(cache_dir)
    assert sorted(m["writer"]["rank"] for m in shards) == [0, 0, 1, 1]  # 3 samples per rank, 2 per shard
    assert {m["writer"]["world_size"] for m in shards} == {2} and len(
        {m["writer"]["job"] for m in shards}
    ) == 1
    assert sum(m["counts"]["samples"] for m in shards) == SAMPLES
    assert_same_cache(cache_dir, reference)
    assert "samples/s" in result.stderr and "ROIs / image" in result.stdout
    assert "distributed_backend=gloo" in result.stderr and "Starting with 2 processes" in result.stderr


@pytest.mark.slow
def test_sigkilled_job_resumes_to_the_uninterrupted_cache_and_redoes_no_sample(
    tiny_gdino, reference, tmp_path
):
    cache_dir = tmp_path / "cache"
    slow = job_overrides(tiny_gdino, cache_dir, "shard_size=1", "+data.dataset.delay_s=0.5")
    with open(tmp_path / "killed.log", "w") as log:
        job = subprocess.Popen(script(slow), cwd=tmp_path, env=ENV, stdout=log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 240
        while not list((cache_dir / "shards").glob("*.json")):  # the first committed shard
            assert job.poll() is None, (tmp_path / "killed.log").read_text()[-3000:]
            assert time.monotonic() < deadline, "no shard after 240 s"
            time.sleep(0.05)
        job.send_signal(signal.SIGKILL)
        job.wait(timeout=60)
    assert job.returncode == -signal.SIGKILL
    before = {t for m in writers(cache_dir) for t in m["samples"]}
    assert 1 <= len(before) < SAMPLES  # killed mid-run

    stats = run_in_process(job_overrides(tiny_gdino, cache_dir, "shard_size=1"))
    assert (stats["skipped"], stats["samples"]) == (len(before), SAMPLES - len(before))
    jobs: dict[str, list[str]] = {}
    for manifest in writers(cache_dir):
        jobs.setdefault(manifest["writer"]["job"], []).extend(manifest["samples"])
    first, second = jobs.values()
    assert set(first) == before and not set(first) & set(second) and len(first) + len(second) == SAMPLES
    assert_same_cache(cache_dir, reference)


def test_two_jobs_splitting_the_split_merge_into_the_one_job_cache(tiny_gdino, reference, tmp_path):
    for part in (0, 1):
        args = job_overrides(tiny_gdino, tmp_path / f"part{part}", "parts=2", f"part={part}", "shard_size=2")
        stats = run_in_process(args)
        assert (stats["samples"], stats["in_cache"]) == (SAMPLES // 2, SAMPLES // 2)
    merge_caches([tmp_path / "part0", tmp_path / "part1"], tmp_path / "merged")
    assert_same_cache(tmp_path / "merged", reference)


def make_cache(root: Path, tokens, name: str, description=None, split: str = "train") -> RoiCache:
    cache = RoiCache.create(root, description or {"name": "tiny", "k": 1})
    cache.write_shard(name, [entry(t, [[8.0, 4.8, 40.0, 24.0]], (48, 80)) for t in tokens], split=split)
    return cache


def test_foreign_truncated_corrupt_unknown_and_doubled_shards_name_the_file(tmp_path):
    cache = make_cache(tmp_path / "c", ["train/sample-000", "train/sample-001"], "a")
    other = make_cache(tmp_path / "o", ["train/sample-002"], "b", {"name": "tiny", "k": 2})
    for suffix in (".json", ".pt"):  # a shard of another detector config, moved into this cache
        shutil.copy(other.shard_dir / f"b{suffix}", cache.shard_dir)
    with pytest.raises(
        RoiCacheError,
        match=rf"foreign ROI cache shard \S*/c/shards/b\.json: format 2, version {other.version} .*"
        rf"this cache is format 2, version {cache.version}",
    ):
        RoiCache.open(cache.root).refresh()
    for suffix in (".json", ".pt"):
        (cache.shard_dir / f"b{suffix}").unlink()

    tensor = cache.shard_dir / "a.pt"
    data = tensor.read_bytes()
    tensor.write_bytes(data[:-7])  # a copy that stopped early
    with pytest.raises(
        RoiCacheError,
        match=rf"truncated or overwritten ROI cache shard \S*a\.pt: {len(data) - 7} bytes, its manifest "
        rf"a\.json says {len(data)}",
    ):
        RoiCache.open(cache.root).has("train/sample-000")
    tensor.write_bytes(data[:200] + bytes([data[200] ^ 0xFF]) + data[201:])  # same size, one byte flipped
    sha = r"corrupt ROI cache shard \S*a\.pt: its sha256 differs from a\.json"
    with pytest.raises(RoiCacheError, match=sha + r" \(reading sample 'train/sample-000'\)"):
        RoiCache.open(cache.root).read("train/sample-000", (48, 80))
    with pytest.raises(RoiCacheError, match=sha):  # a resumed job checks before it skips
        pending_indices(RigDataset(split="train"), RoiCache.open(cache.root), "train", None)
    tensor.write_bytes(data)

    (cache.shard_dir / "z.json").write_text("{not json")
    with pytest.raises(RoiCacheError, match=r"corrupt ROI cache shard manifest \S*z\.json: JSONDecodeError"):
        RoiCache.open(cache.root).refresh()
    (cache.shard_dir / "z.json").unlink()

    cache.write_shard("u", [entry("train/sample-999", [], (48, 80), (), (), ())], split="train")
    with pytest.raises(
        RoiCacheError,
        match=r"shard \S*u\.json holds 1 samples that split 'train' of this data source does not have "
        r"\(first: 'train/sample-999'\)",
    ):
        pending_indices(RigDataset(split="train"), RoiCache.open(cache.root), "train", None)
    for suffix in (".json", ".pt"):
        (cache.shard_dir / f"u{suffix}").unlink()
    todo, _ = pending_indices(RigDataset(split="train"), RoiCache.open(cache.root), "train", None)
    assert todo == [2, 3]

    cache.write_shard("d", [entry("train/sample-001", [], (48, 80), (), (), ())], split="train")
    with pytest.raises(
        RoiCacheError, match=r"shard \S*d\.json holds sample 'train/sample-001', which shard a\.json"
    ):
        RoiCache.open(cache.root).refresh()
    with pytest.raises(RoiCacheError, match=r"shard \S*d\.json exists already"):
        cache.write_shard("d", [entry("train/sample-003", [], (48, 80), (), (), ())])


def test_merge_joins_the_shards_of_several_jobs_and_converts_format1(tmp_path):
    a = make_cache(tmp_path / "a", ["train/sample-000", "train/sample-001"], "job1-r000-00000")
    b = make_cache(tmp_path / "b", ["train/sample-002"], "job2-r000-00000")
    merged = merge_caches([a.root, b.root], tmp_path / "m")
    assert sorted(merged.index) == ["train/sample-000", "train/sample-001", "train/sample-002"]
    merge_caches([a.root, b.root], tmp_path / "m")  # again: the shards already there are kept
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):  # the script's merge mode
        cfg = compose(
            "pseudo_labels", overrides=[f"merge=[{a.root},{b.root}]", f"cache_dir={tmp_path / 'm'}"]
        )
    assert run(cfg) == {"cache_dir": str(tmp_path / "m"), "version": a.version, "shards": 2, "samples": 3}
    read = CachedRois(str(tmp_path / "m"))({"meta": {"token": "train/sample-002", "image_size": (96, 160)}})
    assert read["boxes"].tolist() == [pytest.approx([16.0, 9.6, 80.0, 48.0])] and read["cam"].tolist() == [3]

    c = make_cache(tmp_path / "c", ["train/sample-001"], "job3-r000-00000")
    with pytest.raises(
        RoiCacheError,
        match=r"cannot merge shard \S*job3-r000-00000\.json: sample "
        r"'train/sample-001' is already in \S*m/shards/job1-r000-00000\.json",
    ):
        merge_caches([c.root], tmp_path / "m")
    d = make_cache(tmp_path / "d", ["train/sample-003"], "job4", {"name": "tiny", "k": 2})
    with pytest.raises(RoiCacheError, match="cannot merge ROI caches of different detector versions"):
        merge_caches([a.root, d.root], tmp_path / "m2")

    old = tmp_path / "old"  # format 1: one file per sample under entries/
    (old / "entries").mkdir(parents=True)
    (old / "manifest.json").write_text(
        json.dumps({"format": 1, "version": "v1", "detector": {"name": "tiny", "k": 1}})
    )
    legacy = {"format": 1, "version": "v1", "token": "train/sample-005", "image_size": [48, 80]}
    legacy.update(
        {
            k: v
            for k, v in entry("train/sample-005", [[8.0, 4.8, 40.0, 24.0]], (48, 80)).items()
            if k in ("boxes", "cam", "score", "label")
        }
    )
    torch.save(legacy, old / "entries" / "train_sample-005.pt")
    with pytest.raises(RoiCacheError, match=rf"is format 1 .*pseudo_labels\.py merge=\[{old}\] cache_dir="):
        CachedRois(str(old))({"meta": {"token": "train/sample-005", "image_size": (48, 80)}})
    merged = merge_caches([old], tmp_path / "m")
    assert merged.read("train/sample-005", (48, 80))["boxes"].tolist() == [
        pytest.approx([8.0, 4.8, 40.0, 24.0])
    ]


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("detector=simulated", "detector simulated has no batched detect_images: it runs online"),
        ("trainer.precision=bf16-mixed", r"trainer.precision=bf16-mixed; set detector.dtype instead"),
    ],
)
def test_job_refuses_online_detectors_and_trainer_precision(override, message, tmp_path):
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("pseudo_labels", overrides=[override, f"cache_dir={tmp_path}"])
    with pytest.raises(ValueError, match=message):
        run(cfg)
