"""The experiment framework end to end: composition, fast_dev_run of every experiment, DDP on 2 CPU
processes, multirun run dirs, kill + resume, eval == train-time metrics, wandb offline, bad values."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import torch
from hydra.utils import instantiate
from omegaconf import OmegaConf

from train_helpers import REPO, TINY, TINY_EVAL, compose_cfg, run_script
from uad.baselines import BASELINES, every_baseline
from uad.eval import evaluate
from uad.lit import UADLitModule
from uad.metrics import per_sample
from uad.train import train

EXPERIMENTS = sorted(p.stem for p in (REPO / "conf" / "experiment").glob("*.yaml"))
# what the nuScenes experiments need on a CI machine: the synthetic town, random init, the CPU
NO_DOWNLOAD = ["data=synthetic", "model.backbone.pretrained=none", "trainer=cpu"]


def test_every_experiment_composes_and_instantiates(tmp_path):
    assert {"synthetic", "uad_base", "uad_tiny", "uad_r50"} <= set(EXPERIMENTS)
    for name in EXPERIMENTS:
        # no weight files on CI: the nuScenes experiments start from ImageNet weights on disk
        overrides = [f"experiment={name}"] + ([] if name == "synthetic" else NO_DOWNLOAD)
        cfg = compose_cfg("train", overrides, tmp_path / name)
        datamodule = instantiate(cfg.data)
        assert datamodule.labeler.grid.size == cfg.model.bev_size
        lit = UADLitModule(
            model=OmegaConf.to_container(cfg.model, resolve=True), optimizer=instantiate(cfg.optimizer)
        )
        assert lit.model.config.bev_size == cfg.model.bev_size
    nuscenes = compose_cfg("train", ["experiment=uad_base"], tmp_path / "nus")
    assert nuscenes.data.dataset._target_.endswith("NuScenesDataset") and nuscenes.model.bev_size == 200


def test_driving_path_experiment_is_the_recipe_its_records_ran(tmp_path):
    """The records of the selected driving recipe were trained with command-line overrides of
    driving_target; `experiment=driving_path` must compose to the same config, tags and Hydra's
    own run settings aside."""
    overrides = [
        "model.planner.prior=target_point_mlp",
        "model.planner.prior_residual_weight=1.0",
        "model.planner.path_read=true",
    ]
    named = compose_cfg("train", ["experiment=driving_path"], tmp_path / "named")
    spelled = compose_cfg("train", ["experiment=driving_target", *overrides], tmp_path / "spelled")
    named, spelled = (OmegaConf.to_container(c, resolve=True) for c in (named, spelled))
    assert named.pop("tags") == [*spelled.pop("tags"), "path_read"]
    named.pop("hydra"), spelled.pop("hydra")  # the run dir and the override list name the experiment
    assert named == spelled


@pytest.mark.parametrize(
    "group,choices",
    [
        ("trainer", ["default", "cpu", "ddp_sim"]),
        ("logger", ["tensorboard", "csv", "wandb", "many"]),
    ],
)
def test_trainer_and_logger_groups_instantiate(tmp_path, monkeypatch, group, choices):
    from uad.instantiate import instantiate_callbacks, instantiate_loggers

    monkeypatch.setenv("WANDB_MODE", "offline")
    for choice in choices:
        cfg = compose_cfg("train", [f"{group}={choice}"], tmp_path / choice)
        if group == "trainer":
            trainer = instantiate(cfg.trainer, callbacks=instantiate_callbacks(cfg.callbacks), logger=False)
            assert trainer.num_devices == cfg.trainer.devices
        else:
            assert len(instantiate_loggers(cfg.logger)) == (3 if choice == "many" else 1)
    for gpu_choice in ("gpu", "ddp"):  # compose only: no GPU here
        assert (
            compose_cfg("train", [f"trainer={gpu_choice}"], tmp_path / gpu_choice).trainer.accelerator
            == "gpu"
        )


def test_scheduler_spans_the_fit_or_the_total_steps_the_config_sets(tmp_path):
    """experiment=synthetic anneals over its whole fit; an explicit total_steps lays the cosine over that."""
    cfg = compose_cfg("train", ["experiment=synthetic"], tmp_path / "fit")
    assert cfg.scheduler.total_steps is None and cfg.trainer.max_steps == 600
    longer = compose_cfg("train", ["experiment=synthetic", "scheduler.total_steps=800"], tmp_path / "set")
    for config, total in ((cfg, 600), (longer, 800)):
        lit = UADLitModule(
            model=OmegaConf.to_container(config.model, resolve=True),
            optimizer=instantiate(config.optimizer),
            scheduler=instantiate(config.scheduler),
        )
        lit.trainer = SimpleNamespace(estimated_stepping_batches=600)
        factor = lit.configure_optimizers()["lr_scheduler"]["scheduler"].lr_lambdas[0]
        warmup, floor = config.scheduler.warmup_steps, config.scheduler.min_lr_ratio
        expected = 0.5 * (1 + math.cos(math.pi * (600 - warmup) / (total - warmup)))
        assert factor(600) == pytest.approx(floor + (1 - floor) * expected)
    assert factor(600) == pytest.approx(0.17, abs=0.01)  # 800: the fit stops at 17 % of the peak


def test_bad_config_value_is_named(tmp_path):
    cfg = compose_cfg("train", ["model.theta=7"], tmp_path)
    with pytest.raises(ValueError, match="theta=7"):
        train(cfg)


def test_non_finite_loss_names_step_and_terms(tmp_path):
    from uad.model.example_batch import example_batch

    cfg = compose_cfg("train", TINY, tmp_path)
    lit = UADLitModule(model=OmegaConf.to_container(cfg.model, resolve=True))
    batch = example_batch(batch_size=2, image_hw=(64, 112), bev_size=16)
    batch["gt_traj"][0, 0, 0] = float("nan")
    with pytest.raises(
        FloatingPointError, match=r"non-finite training loss .* global step 0 .*terms: .*imi=nan"
    ):
        lit.training_step(batch, 0)


@pytest.mark.slow
@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_every_experiment_fast_dev_run(tmp_path, experiment):
    # the experiment's architecture (backbone, depth, switches) at a CPU-sized input and BEV grid
    shrink = [
        "model.image_size=[64,112]",
        "model.bev_size=16",
        "model.theta=30",
        "data.dataset.num_scenes.train=1",
        "data.dataset.num_scenes.val=1",
        "data.dataset.queue_length=2",
    ]
    extra = (
        []
        if experiment == "synthetic"
        else [*NO_DOWNLOAD, "detector=simulated", "model.encoder.layers=1", "data.batch_size=1"]
    )
    if experiment.startswith("driving"):  # two short recovery drives instead of the recipe's 48
        extra += ["data.dataset.recovery.episodes=2", "data.dataset.recovery.length=60"]
    cfg = compose_cfg("train", [f"experiment={experiment}", "debug=fast_dev_run", *extra, *shrink], tmp_path)
    metrics, _ = train(cfg)
    assert math.isfinite(metrics["train/loss"])


@pytest.fixture(scope="module")
def trained_run(tmp_path_factory):
    """One tiny in-process training run with evaluation: (metrics, objects, run dir)."""
    out = tmp_path_factory.mktemp("trained") / "run"
    cfg = compose_cfg("train", ["experiment=synthetic", *TINY, "logger=csv", "trainer.max_epochs=2"], out)
    metrics, objects = train(cfg)
    return metrics, objects, out


@pytest.mark.slow
def test_train_writes_checkpoints_config_tables_and_figures(trained_run):
    metrics, objects, out = trained_run
    assert (out / "checkpoints" / "last.ckpt").is_file()
    assert (out / "config_resolved.yaml").is_file() and (out / "objectness_pr_roc.png").is_file()
    tables = (out / "tables.md").read_text()
    for heading in (
        "NoAvg",
        "TemAvg",
        "BEV-Planner",
        "Per command",
        "Where the expert brakes for an obstacle",
    ):
        assert heading in tables
    titles = [BASELINES[name].title for name in every_baseline()]  # the four train.yaml lists
    for protocol_block in tables.split("\n### ")[1:4]:  # the NoAvg, TemAvg and BEV-Planner tables
        names = [ln.split("|")[1].strip() for ln in protocol_block.splitlines() if ln.startswith("| ")][1:]
        assert names == ["UAD (ours)", *titles], protocol_block
    comparison = "UAD vs the baseline with the same non-camera inputs (Ego-state MLP, reads ego_motion, ego_status, command)"
    assert comparison in tables and "| ΔL2 Avg (m) |" in tables and "| ΔCol. Avg (%) |" in tables
    report = json.loads((out / "metrics.json").read_text())
    assert list(report["rows"]) == ["UAD (ours)", *titles]
    assert report["same_input_baseline"] == "ego_state_mlp" and report["input_setting"] == "ego"
    for row in report["rows"].values():
        assert row["braking/noavg/n"] + row["not_braking/noavg/n"] == row["noavg/n"]
    logged = (out / "csv" / "metrics.csv").read_text().splitlines()[0].split(",")
    for key in (
        "train/loss",
        "train/imi",
        "train/spat",
        "train/drm",
        "train/dir",
        "train/cons",
        "train/plan_reach_m",
        "train/gt_reach_m",
        "val/noavg/l2_avg",
    ):
        assert key in logged
    assert any(k.startswith("lr-") for k in logged)
    checkpoint = torch.load(out / "checkpoints" / "last.ckpt", map_location="cpu", weights_only=False)
    assert checkpoint["hyper_parameters"]["model"]["bev_size"] == 16
    # every sample's NoAvg numbers beside metrics.json, and the mean of each training term
    data = per_sample.load(out / "per_sample.npz")
    assert data["braking"].min() >= 0  # the town flags every sample
    for name, title in (("model", "UAD (ours)"), ("mean_trajectory", "Mean trajectory")):
        for metric in ("l2", "col"):
            mean = per_sample.sample_values(data["rows"][name], metric).mean()
            assert mean == pytest.approx(report["rows"][title][f"noavg/{metric}_avg"], abs=1e-5)
    terms = json.loads((out / "train_terms.json").read_text())
    assert terms["steps"] == 4 and set(terms["mean_last_n"]) >= {"loss", "drm", "imi", "spat", "dir", "cons"}


@pytest.mark.slow
def test_eval_reproduces_train_time_metrics_and_refuses_other_models(trained_run, tmp_path):
    metrics, objects, out = trained_run
    best = objects["evaluated_ckpt"]
    cfg = compose_cfg("eval", ["experiment=synthetic", *TINY_EVAL, f"ckpt_path={best}"], tmp_path / "eval")
    rows, _ = evaluate(cfg)
    for key, value in rows["UAD (ours)"].items():
        if "objectness" in key:
            continue
        assert value == pytest.approx(objects["rows"]["UAD (ours)"][key], rel=1e-5, abs=1e-6, nan_ok=True), (
            key
        )
    # the baselines are refitted in the eval process with the same seed: the same numbers
    for key, value in rows["Ego-motion MLP"].items():
        assert value == pytest.approx(objects["rows"]["Ego-motion MLP"][key], rel=1e-5, nan_ok=True), key
    assert (tmp_path / "eval" / "metrics.json").is_file() and (tmp_path / "eval" / "tables.md").is_file()
    # eval.py writes the per-sample file too: the same samples, the same numbers as train's evaluation
    evaluated, trained = (per_sample.load(d / "per_sample.npz") for d in (tmp_path / "eval", out))
    assert evaluated["token"].tolist() == trained["token"].tolist() and len(trained["token"]) == 4
    assert list(evaluated["rows"]) == ["model", *every_baseline()]
    for name in evaluated["rows"]:
        assert np.allclose(evaluated["rows"][name]["l2"], trained["rows"][name]["l2"], atol=1e-5)
        assert np.array_equal(evaluated["rows"][name]["col"], trained["rows"][name]["col"])
    other = compose_cfg(
        "eval",
        ["experiment=synthetic", *TINY_EVAL, "model.theta=45", "model.decoder.window=2", f"ckpt_path={best}"],
        tmp_path / "eval2",
    )
    with pytest.raises(
        ValueError, match=r"(?s)model\.decoder\.window: checkpoint=1 config=2.*model\.theta: checkpoint=30"
    ):
        evaluate(other)


@pytest.mark.slow
def test_wandb_offline_writes_a_run(tmp_path, monkeypatch):
    monkeypatch.setenv("WANDB_MODE", "offline")
    monkeypatch.setenv("WANDB_SILENT", "true")
    cfg = compose_cfg(
        "train",
        ["experiment=synthetic", *TINY, "logger=wandb", "evaluate=false", "baseline=false"],
        tmp_path / "run",
    )
    train(cfg)
    runs = list((tmp_path / "run" / "wandb").glob("offline-run-*"))
    assert len(runs) == 1 and any(runs[0].glob("*.wandb"))


def _cli(tmp_path: Path, *extra: str) -> list[str]:
    return [
        "train.py",
        "experiment=synthetic",
        *TINY,
        "logger=csv",
        f"paths.log_dir={tmp_path / 'logs'}",
        *extra,
    ]


@pytest.mark.slow
def test_ddp_sim_trains_and_evaluates_in_two_processes(tmp_path):
    run_dir = tmp_path / "ddp"
    result = run_script(_cli(tmp_path, "trainer=ddp_sim", f"hydra.run.dir={run_dir}"), REPO)
    assert result.returncode == 0, result.stderr[-3000:]
    log = result.stdout + result.stderr
    assert "Starting with 2 processes" in log
    rows = json.loads((run_dir / "metrics.json").read_text())["rows"]
    # 1 val scene, limit 2 batches of 2 per rank, 2 ranks: the metrics (model and baselines) saw 8 samples
    assert len(rows) == 5 and all(row["noavg/n"] == 8 for row in rows.values())
    # per-sample records gathered from both ranks on rank 0: the 8 samples once each, the same numbers
    data = per_sample.load(run_dir / "per_sample.npz")
    assert len(set(data["token"].tolist())) == len(data["token"]) == 8
    for metric in ("l2", "col"):
        mean = per_sample.sample_values(data["rows"]["model"], metric).mean()
        assert mean == pytest.approx(rows["UAD (ours)"][f"noavg/{metric}_avg"], abs=1e-5)
    # both ranks ran in run_dir: nothing else lies beside it but the run index under the log dir
    written = sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*") if p.is_file())
    assert [w for w in written if not w.startswith(("ddp/", "logs/run_index/"))] == [], written


@pytest.mark.slow
def test_multirun_of_ddp_jobs_keeps_each_job_in_its_own_dir(tmp_path):
    sweep = tmp_path / "sweep"
    args = _cli(tmp_path, "trainer=ddp_sim", "evaluate=false", "baseline=false", f"hydra.sweep.dir={sweep}")
    result = run_script(["train.py", "-m", *args[1:], "seed=1,2"], REPO)
    assert result.returncode == 0, result.stderr[-3000:]
    jobs = sorted(p for p in sweep.iterdir() if p.is_dir() and p.name != ".hydra")
    assert [p.name for p in jobs] == ["0", "1"]
    for job in jobs:
        assert (job / "checkpoints" / "last.ckpt").is_file() and (job / "csv" / "metrics.csv").is_file()
    assert not (tmp_path / "logs").exists() or not any((tmp_path / "logs").rglob("last.ckpt"))


def _final_weights(run_dir: Path) -> dict:
    return torch.load(run_dir / "checkpoints" / "last.ckpt", map_location="cpu", weights_only=False)


@pytest.mark.slow
def test_killed_run_resumes_from_last_to_the_uninterrupted_result(tmp_path):
    common = [
        "trainer.max_epochs=2",
        "trainer.limit_train_batches=3",
        "evaluate=false",
        "baseline=false",
        "trainer.limit_val_batches=1",
        "trainer.check_val_every_n_epoch=1",  # each epoch's validation writes last.ckpt
        "callbacks.visualization=null",
    ]
    straight = tmp_path / "straight"
    result = run_script(_cli(tmp_path, *common, f"hydra.run.dir={straight}"), REPO)
    assert result.returncode == 0, result.stderr[-3000:]

    killed = tmp_path / "killed"
    ckpt = killed / "checkpoints" / "last.ckpt"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        [sys.executable, *_cli(tmp_path, *common, f"hydra.run.dir={killed}")],
        cwd=REPO,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.time() + 600
    while time.time() < deadline and proc.poll() is None:  # kill as soon as a complete checkpoint exists
        try:
            if torch.load(ckpt, map_location="cpu", weights_only=False)["global_step"] < 6:
                break
        except Exception:  # not written yet, or still being written
            pass
        time.sleep(0.1)
    assert proc.poll() is None, "the run ended before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert torch.load(ckpt, map_location="cpu", weights_only=False)["global_step"] < 6

    resumed = run_script(
        _cli(tmp_path, *common, f"ckpt_path={killed}", f"hydra.run.dir={tmp_path / 'resumed'}"), REPO
    )
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    a, b = _final_weights(straight), _final_weights(killed)
    assert a["global_step"] == b["global_step"] == 6
    for key, value in a["state_dict"].items():
        assert torch.equal(value, b["state_dict"][key]), key
