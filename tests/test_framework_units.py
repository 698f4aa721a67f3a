"""Unit tests of the framework's small pieces: schedule, parameter groups, checkpoint handling."""

import pytest
import torch

from uad.checkpoint import close_finished_epoch, config_differences, resolve_ckpt_path, run_dir_of
from uad.optim import param_groups, warmup_cosine


def test_warmup_then_cosine_to_min_ratio():
    opt = torch.optim.SGD([torch.nn.Parameter(torch.zeros(1))], lr=1.0)
    sched = warmup_cosine(opt, total_steps=110, warmup_steps=10, warmup_ratio=0.5, min_lr_ratio=0.01)
    lrs = []
    for _ in range(110):
        lrs.append(opt.param_groups[0]["lr"])
        opt.step()
        sched.step()
    assert lrs[0] == pytest.approx(0.5)
    assert lrs[5] == pytest.approx(0.75)
    assert lrs[10] == pytest.approx(1.0)
    assert lrs[60] == pytest.approx(0.01 + 0.99 * 0.5)
    assert opt.param_groups[0]["lr"] == pytest.approx(0.01)


def test_backbone_gets_scaled_learning_rate():
    model = torch.nn.Module()
    model.backbone = torch.nn.Linear(2, 2)
    model.head = torch.nn.Linear(2, 2)
    groups = {g["name"]: g for g in param_groups(model, lr=1e-3, backbone_lr_mult=0.1)}
    assert groups["backbone"]["lr"] == pytest.approx(1e-4) and groups["main"]["lr"] == pytest.approx(1e-3)
    assert len(groups["backbone"]["params"]) == 2 and len(groups["main"]["params"]) == 2


def test_config_differences_name_each_key():
    saved = {"theta": 4, "decoder": {"window": 2, "layers": 6}, "augment": {"rotations": [90, 180]}}
    current = {"theta": 8, "decoder": {"window": 2, "layers": 6}, "augment": {"rotations": (90, 180)}}
    assert config_differences(saved, current) == ["model.theta: checkpoint=4 config=8"]
    current["extra"] = 1
    assert "model.extra: checkpoint='<missing>' config=1" in config_differences(saved, current)
    # a key that older code did not write is its default: equal to a config at the default, not another
    del current["extra"]
    current["theta"] = 4
    assert config_differences(saved, {**current, "use_target_point": False}) == []
    assert config_differences(saved, {**current, "use_target_point": True}) == [
        "model.use_target_point: checkpoint=False config=True"
    ]


def test_resolve_ckpt_path(tmp_path):
    assert resolve_ckpt_path(None, str(tmp_path), "train", "x") is None
    with pytest.raises(FileNotFoundError, match="ckpt_path=last: no checkpoint matches"):
        resolve_ckpt_path("last", str(tmp_path), "train", "synthetic")
    run = tmp_path / "train" / "synthetic" / "runs" / "r1"
    (run / "checkpoints").mkdir(parents=True)
    (run / "checkpoints" / "last.ckpt").write_bytes(b"x")
    found = resolve_ckpt_path("last", str(tmp_path), "train", "synthetic")
    assert found.endswith("r1/checkpoints/last.ckpt")
    assert resolve_ckpt_path(str(run), str(tmp_path), "train", "synthetic") == found
    assert run_dir_of(found) == run.resolve()
    with pytest.raises(FileNotFoundError, match="no such checkpoint file"):
        resolve_ckpt_path(str(tmp_path / "nope.ckpt"), str(tmp_path), "train", "x")


def test_config_differences_ignore_where_weights_came_from():
    saved = {"backbone": {"name": "resnet18", "weights_dir": "/a", "checkpoint": None}, "compile": False}
    current = {
        "backbone": {"name": "resnet18", "weights_dir": "/b", "checkpoint": "/b/x.pth"},
        "compile": True,
    }
    assert config_differences(saved, current) == []


def _fit_loop_state(epoch: dict, batches: int, is_last_batch: bool) -> dict:
    """The fit-loop part of a Lightning checkpoint, as written during epoch 0 after `batches` steps."""
    four = dict(ready=batches, started=batches, processed=batches, completed=batches)
    two = dict(ready=batches, completed=batches)
    return {
        "loops": {
            "fit_loop": {
                "epoch_progress": {"current": dict(epoch), "total": dict(epoch)},
                "epoch_loop.batch_progress": {
                    "current": dict(four),
                    "total": dict(four),
                    "is_last_batch": is_last_batch,
                },
                "epoch_loop.scheduler_progress": {"current": dict(two), "total": dict(two)},
                "epoch_loop.automatic_optimization.optim_progress": {
                    "optimizer": {
                        "step": {"current": dict(two), "total": dict(two)},
                        "zero_grad": {
                            "current": {**two, "started": batches},
                            "total": {**two, "started": batches},
                        },
                    }
                },
            }
        }
    }


def test_epoch_end_checkpoint_resumes_at_the_next_epoch_start():
    ckpt = _fit_loop_state(dict(ready=1, started=1, processed=1, completed=0), 3, is_last_batch=True)
    assert close_finished_epoch(ckpt)
    fit = ckpt["loops"]["fit_loop"]
    assert fit["epoch_progress"]["current"] == dict(ready=1, started=1, processed=1, completed=1)
    assert fit["epoch_progress"]["total"]["completed"] == 1
    assert set(fit["epoch_loop.batch_progress"]["current"].values()) == {0}
    assert fit["epoch_loop.batch_progress"]["total"]["completed"] == 3  # totals are history: kept
    assert not fit["epoch_loop.batch_progress"]["is_last_batch"]
    optim = fit["epoch_loop.automatic_optimization.optim_progress"]["optimizer"]
    assert set(optim["step"]["current"].values()) == {0} and optim["step"]["total"]["completed"] == 3


def test_mid_epoch_checkpoint_is_left_as_saved():
    mid = _fit_loop_state(dict(ready=1, started=1, processed=0, completed=0), 2, is_last_batch=False)
    before = repr(mid)
    assert not close_finished_epoch(mid)
    assert repr(mid) == before
    assert not close_finished_epoch({"state_dict": {}})  # a weights-only file has no loops
