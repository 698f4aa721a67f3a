"""scripts/benchmark.py modes at toy size: each runs and writes JSON with the expected fields.

Timings are never asserted; only structure, consistency (shares add up to 1) and the config path.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest
import torch
from hydra import compose, initialize_config_dir

from uad import CONFIG_DIR
from uad.benchmarks.inference import STAGES
from uad.benchmarks.runner import run
from uad.benchmarks.timing import autocast, summarize
from uad.benchmarks.training import PHASES

ROOT = Path(__file__).resolve().parents[1]
# a seconds-fast uad_synthetic: 64x112 images, BEV 20x20, C=32, one encoder layer
TOY = [
    "model=uad_synthetic",
    "model.image_size=[64,112]",
    "model.bev_size=20",
    "model.channels=32",
    "model.encoder.heads=2",
    "model.encoder.ffn_dim=64",
    "model.perception.heads=2",
    "model.perception.ffn_dim=64",
    "model.decoder.heads=2",
    "model.planner.heads=2",
    "iterations=2",
    "warmup=1",
    "threads=1",
]
TOY_DATA = [
    "data.dataset.num_scenes.train=1",
    "data.dataset.num_scenes.val=1",
    "data.dataset.num_scenes.test=1",
    "data.batch_size=2",
    "data.num_workers=0",
]


def compose_benchmark(*overrides: str):
    with initialize_config_dir(CONFIG_DIR, version_base="1.3"):
        return compose("benchmark", overrides=[*TOY, *overrides])


def load(path: Path) -> dict:
    out = json.loads(path.read_text())
    assert out["machine"]["cpu"] and out["machine"]["torch"] == torch.__version__
    assert out["machine"]["threads"] >= 1
    return out


def check_entry(entry: dict, iterations: int = 2) -> None:
    assert set(entry["modules"]) == set(STAGES)
    for m in entry["modules"].values():
        assert m["n"] == iterations and m["p25"] <= m["median"] <= m["p75"]
    assert sum(m["share"] for m in entry["modules"].values()) == pytest.approx(1.0)
    assert entry["fps"] == pytest.approx(1000.0 / entry["total"]["median"])
    assert entry["peak_memory_mb"] > 0 and entry["memory_kind"] == "cpu_peak_rss"
    assert all(len(v) == iterations for v in entry["iterations_ms"].values())


def test_latency_writes_json(tmp_path, capsys):
    out = tmp_path / "latency.json"
    result = run(compose_benchmark("mode=latency", f"out={out}"))
    data = load(out)
    assert data["mode"] == "latency" and data == json.loads(json.dumps(result))
    (entry,) = data["entries"]
    check_entry(entry)
    assert entry["theta"] == 4.0 and entry["bev_size"] == 20 and entry["image_size"] == [64, 112]
    assert entry["cameras"] == 6  # the data config's rig: nuScenes' six
    printed = capsys.readouterr().out
    assert "| Angular Partition |" in printed and "Machine:" in printed


def test_latency_follows_the_data_rig(tmp_path):
    out = tmp_path / "latency.json"
    run(compose_benchmark("mode=latency", "data.dataset.rig=stp3", "iterations=1", f"out={out}"))
    (entry,) = load(out)["entries"]
    assert entry["cameras"] == 4 and entry["modules"]["Backbone"]["n"] == 1


def test_latency_times_the_driving_head(tmp_path):
    """The driving recipe's head (plan prior, target point, the BEV read along the prior's path) is
    timed as `forward` runs it: the planning stage gets the prior's plan and F_b."""
    out = tmp_path / "latency.json"
    head = [
        "model.planner.prior=target_point_mlp",
        "model.use_target_point=true",
        "model.planner.path_read=true",
    ]
    run(compose_benchmark("mode=latency", *head, "iterations=1", f"out={out}"))
    (entry,) = load(out)["entries"]
    check_entry(entry, iterations=1)
    assert entry["modules"]["Planning Head"]["n"] == 1


def test_latency_bf16_autocast_runs(tmp_path):
    """The bf16-mixed lever: the whole forward runs under CPU autocast."""
    out = tmp_path / "bf16.json"
    run(compose_benchmark("mode=latency", "trainer.precision=bf16-mixed", "iterations=1", f"out={out}"))
    (entry,) = load(out)["entries"]
    assert entry["precision"] == "bf16-mixed"
    check_entry(entry, iterations=1)


def test_scaling_over_theta_and_size(tmp_path, capsys):
    out = tmp_path / "scaling.json"
    run(
        compose_benchmark(
            "mode=scaling",
            "thetas=[4,30]",
            "sizes=[{bev_size:10,image_size:[32,64]},{bev_size:20,image_size:[64,112]}]",
            "iterations=1",
            "warmup=0",
            f"out={out}",
        )
    )
    data = load(out)
    assert [e["theta"] for e in data["thetas"]] == [4.0, 30.0]
    assert [e["num_sectors"] for e in data["thetas"]] == [90, 12]
    assert [e["bev_size"] for e in data["sizes"]] == [10, 20]
    assert data["total_ratio_first_last_theta"] > 0 and data["head_ratio_first_last_theta"] > 0
    for entry in data["thetas"] + data["sizes"]:
        check_entry(entry, iterations=1)
    assert "(x1.00)" in capsys.readouterr().out


@pytest.mark.slow
def test_train_throughput_split(tmp_path):
    out = tmp_path / "train.json"
    """A training step under the bf16-mixed lever (CPU autocast): forward, loss, backward, AdamW."""
    overrides = ["mode=train", *TOY_DATA, "model.augment.rotations=[180]", "trainer.precision=bf16-mixed"]
    frozen_trunk = [
        "model.backbone.frozen_stages=4",
        "model.backbone.trunk_cache=256",
    ]  # as experiment=driving
    run(compose_benchmark(*overrides, *frozen_trunk, f"out={out}"))
    data = load(out)
    assert set(data["phases"]) == set(PHASES)
    assert sum(p["share"] for p in data["phases"].values()) == pytest.approx(1.0)
    assert data["samples_per_s"] > 0 and data["batch_size"] == 2 and data["num_workers"] == 0
    assert data["steps"] == 2 and data["step"]["n"] == 2 and data["precision"] == "bf16-mixed"
    parts = data["modules"]  # the forward phase by part, inclusive, over the timed steps only
    assert set(parts) == {"backbone", "trunk (in backbone)", "bev_encoder", "angular", "decoder", "planner"}
    assert all(p["n"] == 2 and p["median"] > 0 for p in parts.values())
    assert parts["trunk (in backbone)"]["mean"] <= parts["backbone"]["mean"]
    assert (
        data["trunk_cache"]["misses"] > 0 and data["trunk_cache"]["hits"] >= 0
    )  # the first batch is computed
    outer = sum(parts[k]["share"] for k in ("backbone", "bev_encoder", "angular", "decoder", "planner"))
    assert outer <= data["phases"]["forward"]["share"] + 1e-6  # the parts run inside the forward phase


@pytest.mark.slow
def test_data_workers(tmp_path):
    out = tmp_path / "data.json"
    run(compose_benchmark("mode=data", *TOY_DATA, "workers=[0,1]", "iterations=1", f"out={out}"))
    rows = load(out)["rows"]
    assert [(r["mode"], r["workers"]) for r in rows] == [("cold", 0), ("cold", 1)]
    assert all(r["samples_per_s"] > 0 and r["batch_size"] == 2 for r in rows)


def test_script_composes_experiment_overrides(monkeypatch, capsys):
    """The Hydra entry point with an experiment override: it composes, then rejects the bad mode."""
    spec = importlib.util.spec_from_file_location("benchmark_script", ROOT / "scripts" / "benchmark.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    monkeypatch.setattr(sys, "argv", ["benchmark.py", "experiment=uad_tiny", "mode=nope", "out=null"])
    with pytest.raises(SystemExit):
        script.main()
    assert (
        "mode='nope' must be one of ('latency', 'scaling', 'train', 'data', 'detector')"
        in capsys.readouterr().err
    )


def test_bad_inputs():
    with pytest.raises(ValueError, match=r"precision='fp8' is not one of"):
        autocast(torch.device("cpu"), "fp8")
    with pytest.raises(ValueError, match=r"16-mixed' needs a CUDA device"):
        autocast(torch.device("cpu"), "16-mixed")
    with pytest.raises(ValueError, match="sizes: each entry needs exactly bev_size and image_size"):
        run(compose_benchmark("mode=scaling", "thetas=[]", "sizes=[{bev_size:10}]", "out=null"))
    with pytest.raises(ValueError, match="iterations=0 must be >= 1"):
        run(compose_benchmark("mode=latency", "iterations=0", "out=null"))


def test_summarize_percentiles():
    s = summarize([1.0, 2.0, 3.0, 4.0, 5.0])
    assert (s["median"], s["p25"], s["p75"], s["mean"], s["n"]) == (3.0, 2.0, 4.0, 3.0, 5)


def test_compile_lever_wraps_heavy_modules():
    """model.compile=true: the backbone and BEV encoder are torch.compile'd in place (compiled lazily)."""
    from uad.model import UAD
    from uad.model.example_batch import toy_config

    model = UAD.from_dict(toy_config(compile=True))
    assert model.backbone._compiled_call_impl is not None
    assert model.bev_encoder._compiled_call_impl is not None
    assert model.decoder._compiled_call_impl is None


def test_detector_mode_times_the_pseudo_label_step(tmp_path, capsys):
    out = tmp_path / "detector.json"
    args = ["mode=detector", "pseudo_labels.arch=tiny", "pseudo_labels.image_size=[48,80]", f"out={out}"]
    run(compose_benchmark(*args, "pseudo_labels.cameras=2", "pseudo_labels.batches=[1,2]"))
    data = load(out)
    rows = data["rows"]
    assert [(r["dtype"], r["samples"], r["images"]) for r in rows] == [
        ("float32", 1, 2),
        ("float32", 2, 4),
        ("bfloat16", 1, 2),
        ("bfloat16", 2, 4),
    ]
    for r in rows:
        assert r["seconds"]["n"] == 2 and r["images_per_s"] == pytest.approx(
            r["images"] / r["seconds"]["median"]
        )
    assert data["gflops_per_image"] > 0 and data["jpeg"]["images_per_s"] > 0
    assert data["processor_size"] == {"shortest_edge": 48, "longest_edge": 80}
    assert "| bfloat16 | 2 | 4 |" in capsys.readouterr().out


def test_device_check_script_parses_and_defines_every_stage_it_names():
    """scripts/device_check.sh must be ready before a session is lent a GPU: it parses, and every
    stage its header names is a function of it."""
    import re
    import subprocess

    script = ROOT / "scripts" / "device_check.sh"
    assert subprocess.run(["bash", "-n", str(script)], capture_output=True).returncode == 0
    text = script.read_text()
    named = set(re.findall(r"^#   (\w+)  ", text, re.M))
    defined = set(re.findall(r"^(\w+)\(\) \{", text, re.M))
    assert named == {"bench", "cuda", "ddp", "suite"} and named <= defined
