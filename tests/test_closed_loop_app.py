"""Closed loop end to end: the script's config path writes the table, per-route JSON and GIFs; the
train.py hook logs closed_loop/* metrics (DESIGN.md §11)."""

import json

import pytest
from lightning.pytorch.loggers import CSVLogger
from PIL import Image

from test_closed_loop_town import tiny_checkpoint
from train_helpers import compose_cfg
from uad.closed_loop.app import closed_loop_after_fit, drive_seed, run_closed_loop


@pytest.mark.slow
def test_script_config_writes_table_route_json_and_animation(tmp_path):
    overrides = [
        "agent=[expert,constant_velocity]",
        "routes=smoke",
        "route_sets.smoke.count=1",
        "route_sets.smoke.length=60",
        "baselines_fit.num_scenes=1",
        "animation.camera_size=[48,84]",
    ]
    cfg = compose_cfg("closed_loop", overrides, tmp_path / "run")
    lines = []
    summaries = run_closed_loop(cfg, log=lines.append)
    out = tmp_path / "run" / "closed_loop"
    assert list(summaries) == ["expert", "constant_velocity"]
    assert summaries["expert"]["ds"] == 100.0
    table = (out / "summary.md").read_text()
    assert "| Expert (privileged) | **100.0** |" in table and "Constant velocity" in table
    name = next(iter(out.glob("expert/*.json"))).stem
    route = json.loads((out / "expert" / f"{name}.json").read_text())
    assert route["end"] == "completed" and route["town_seed"] == 4004 and "situations" in route
    gif = Image.open(out / "constant_velocity" / f"{name}.gif")
    assert gif.n_frames >= 2
    assert any(line.startswith("benchmark expert:") and "simulated s per wall s" in line for line in lines)


@pytest.mark.slow
def test_train_hook_logs_closed_loop_metrics(tmp_path):
    ckpt = tiny_checkpoint(tmp_path / "tiny.ckpt")
    logger = CSVLogger(tmp_path / "logs", name="csv")
    short = ["route_sets.smoke.count=1", "route_sets.smoke.length=60", "animate=false"]
    short += ["sim.score.timeout_per_metre=0.1", "sim.score.timeout_base=4.0"]
    metrics = closed_loop_after_fit(ckpt, tmp_path, [logger], 7, "smoke", short, log=lambda m: None)
    logger.save()
    assert {"closed_loop/ds", "closed_loop/rc", "closed_loop/collision_pedestrian_per_km"} <= set(metrics)
    assert 0.0 <= metrics["closed_loop/ds"] <= 100.0
    logged = (tmp_path / "logs" / "csv" / "version_0" / "metrics.csv").read_text()
    assert "closed_loop/ds" in logged
    assert len(list((tmp_path / "closed_loop" / "uad").glob("*.json"))) == 1


def test_drive_seed_is_the_given_one_else_the_checkpoints_training_seed(tmp_path):
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    ckpt = run / "checkpoints" / "last.ckpt"
    ckpt.write_bytes(b"")
    assert drive_seed(None, None) == 0  # no checkpoint: the baselines' default seed
    assert drive_seed(None, str(ckpt)) == 0  # a run without config_resolved.yaml
    (run / "config_resolved.yaml").write_text("seed: 3\n")
    assert drive_seed(None, str(ckpt)) == 3  # fitted as its training run fitted them
    assert drive_seed(7, str(ckpt)) == 7  # an explicit seed= wins
