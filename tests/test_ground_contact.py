"""`model.ground_contact`: the label-free ground-contact map (2D ROIs' bottom edges on flat ground),
its head and loss, the stop that ends a plan before the first contact on its path, fine-tuning a
checkpoint that lacks the head, and the closed-loop agent's inference settings."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from uad.closed_loop.agents.uad import with_inference_settings
from uad.geometry import BevGrid
from uad.labels.ground_contact import ground_contact_mask, ground_points
from uad.model import UAD
from uad.model.config import GroundContactConfig
from uad.model.example_batch import example_batch, toy_config
from uad.model.ground_contact import stop_before_contact

FOCAL, CX, CY, HEIGHT = 100.0, 112.0, 64.0, 2.0  # a level camera 2 m above the ground, looking along +y


def forward_camera() -> torch.Tensor:
    """lidar2img [1, 4, 4] of a pinhole at the planning frame's origin (x right, y forward, z up)."""
    to_camera = torch.tensor(
        [[1.0, 0, 0, 0], [0, 0, -1.0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]]
    )  # cam x, y down, z fwd
    intrinsics = torch.tensor([[FOCAL, 0, CX, 0], [0, FOCAL, CY, 0], [0, 0, 1.0, 0], [0, 0, 0, 1.0]])
    return (intrinsics @ to_camera)[None]


def box_standing_at(x: float, y: float, width: float = 0.6, height: float = 1.7) -> list[float]:
    """The 2D box (x0 y0 x1 y1 px) of an upright object whose near face stands on the ground at (x, y)."""
    u0, u1 = CX + FOCAL * (x - width / 2) / y, CX + FOCAL * (x + width / 2) / y
    v_bottom, v_top = CY + FOCAL * HEIGHT / y, CY + FOCAL * (HEIGHT - height) / y
    return [u0, v_top, u1, v_bottom]


def test_a_box_bottom_edge_lands_where_the_object_stands():
    boxes = torch.tensor([box_standing_at(1.0, 10.0), box_standing_at(-3.0, 25.0)])
    xy, valid = ground_points(boxes, torch.zeros(2, dtype=torch.long), forward_camera(), -HEIGHT, samples=3)
    assert valid.all()
    assert torch.allclose(xy[..., 1], torch.tensor([[10.0] * 3, [25.0] * 3]), atol=1e-4)  # the distance
    assert torch.allclose(xy[..., 0], torch.tensor([[0.7, 1.0, 1.3], [-3.3, -3.0, -2.7]]), atol=1e-4)


def test_a_bottom_row_above_the_horizon_meets_no_ground_and_marks_nothing():
    above = torch.tensor([[100.0, 20.0, 120.0, CY - 5.0]])  # the bottom row above the principal row
    _, valid = ground_points(above, torch.zeros(1, dtype=torch.long), forward_camera(), -HEIGHT, samples=3)
    assert not valid.any()
    grid = BevGrid(32, 32.0)
    assert (
        ground_contact_mask(above, torch.zeros(1, dtype=torch.long), forward_camera(), grid, -HEIGHT).sum()
        == 0
    )


def test_the_mask_marks_the_cells_of_the_near_edge_only():
    grid = BevGrid(32, 32.0)  # 2 m cells
    boxes = torch.tensor([box_standing_at(1.0, 11.0)])
    mask = ground_contact_mask(boxes, torch.zeros(1, dtype=torch.long), forward_camera(), grid, -HEIGHT)
    rows, cols = mask.nonzero(as_tuple=True)
    assert rows.unique().tolist() == [21]  # y = 11 m: (11 + 32) / 2 = row 21
    assert cols.unique().tolist() == [16]  # x in [0.7, 1.3] m: column 16
    with pytest.raises(ValueError, match=r"ROI camera ids must be in \[0, 1\)"):
        ground_contact_mask(boxes, torch.ones(1, dtype=torch.long), forward_camera(), grid, -HEIGHT)


def straight_plan(reach: float = 18.0, steps: int = 6) -> torch.Tensor:
    y = torch.linspace(reach / steps, reach, steps)
    return torch.stack([torch.zeros(steps), y], -1)[None]  # (1, T, 2)


def contact_at(grid: BevGrid, x: float, y: float) -> torch.Tensor:
    """[1, H, W] probability 1 in the cell holding (x, y), 0 elsewhere."""
    prob = torch.zeros(1, grid.size, grid.size)
    prob[0, int((y + grid.half_range) // grid.cell_size), int((x + grid.half_range) // grid.cell_size)] = 1.0
    return prob


def test_the_stop_ends_the_plan_before_a_contact_on_its_path():
    grid = BevGrid(64, 32.0)  # 1 m cells
    plan = straight_plan()
    stopped, free = stop_before_contact(plan, contact_at(grid, 0.0, 10.0), grid, 0.5, 1.25, 3.0)
    assert float(free[0]) == 10.0  # the first point of the path inside the cell [10, 11) m
    reach = stopped[0, :, 1]
    assert float(reach.max()) == pytest.approx(float(free[0]) - 3.0, abs=1e-5)
    assert torch.equal(stopped[0, :2], plan[0, :2])  # the waypoints short of the cut are kept
    assert (reach[1:] - reach[:-1] >= 0).all()


@pytest.mark.parametrize(("x", "y"), [(4.0, 10.0), (0.0, 24.0), (0.0, -6.0)])
def test_the_stop_leaves_a_plan_whose_path_is_free(x, y):
    """A contact 4 m to the side (outside the 1.25 m corridor), past the plan's end, or behind the car."""
    grid = BevGrid(64, 32.0)
    plan = straight_plan()
    stopped, free = stop_before_contact(plan, contact_at(grid, x, y), grid, 0.5, 1.25, 3.0)
    assert torch.equal(stopped, plan) and torch.isinf(free).all()


def test_a_contact_inside_the_margin_stops_the_car_where_it_stands():
    grid = BevGrid(64, 32.0)
    stopped, _ = stop_before_contact(straight_plan(), contact_at(grid, 0.0, 2.0), grid, 0.5, 1.25, 3.0)
    assert torch.allclose(stopped, torch.zeros_like(stopped), atol=1e-6)


def contact_config(**ground_contact) -> dict:
    return toy_config(ground_contact={"enabled": True, "ground_z": -1.84, **ground_contact})


def roi(box, label: int) -> dict:
    return {
        "boxes": torch.tensor([box]),
        "cam": torch.zeros(1, dtype=torch.long),
        "score": torch.ones(1),
        "label": torch.tensor([label]),
    }


def test_the_head_trains_on_the_rois_per_group_on_a_finer_grid():
    torch.manual_seed(0)
    batch = example_batch(batch_size=2, image_hw=(64, 112), bev_size=20, half_range=51.2)
    batch["rois"][0] = roi([40.0, 20.0, 60.0, 45.0], label=1)  # a pedestrian in CAM_FRONT
    model = UAD(contact_config(upsample=2)).train()
    out = model(batch)
    assert out["contact_logit"].shape == (2, 3, 40, 40)  # (B, groups, 20 * 2, 20 * 2)
    target = model.contact.targets(batch["rois"], batch["lidar2img"])
    assert target[0, 1].sum() >= 1 and target[0, [0, 2]].sum() == 0 and target[1].sum() == 0
    total, terms = model.loss(batch, out)
    assert terms["contact"] > 0
    total.backward()
    assert model.contact.net[0].weight.grad.abs().sum() > 0


def test_evaluation_stops_the_plan_for_the_groups_it_heeds_only():
    batch = example_batch(batch_size=2, image_hw=(64, 112), bev_size=20, half_range=51.2)
    model = UAD(contact_config(stop_threshold=0.5)).eval()
    head = model.contact.net[-1]
    with torch.no_grad():  # every cell certain of a barrier, of nothing else
        head.weight.zero_()
        head.bias.fill_(-20.0)
        head.bias.view(3, -1)[2] = 20.0
        out = model(batch)
        assert torch.equal(out["traj"], out["traj_unstopped"])  # barriers are not heeded
        head.bias.view(3, -1)[1] = 20.0  # and now a pedestrian in every cell: the car stands
        out = model(batch)
    assert torch.allclose(out["traj"], torch.zeros_like(out["traj"]))
    assert out["traj_unstopped"].abs().sum() > 0
    model.train()
    assert "traj_unstopped" not in model(batch)  # training imitates the plan as the head makes it


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"enabled": True}, "model.ground_contact.enabled=true needs model.ground_contact.ground_z"),
        ({"stop_threshold": 1.5}, r"model.ground_contact.stop_threshold=1.5 must be in \(0, 1\)"),
        ({"pos_weight": 0.0}, "pos_weight=0.0 > 0"),
        ({"stop_margin": -1.0}, "stop_margin=-1.0 must be >= 0"),
        (
            {"stop_groups": ["cyclist"]},
            r"stop_groups=\['cyclist'\]: choose from \['vehicle', 'pedestrian', 'barrier'\]",
        ),
        ({"upsample": 0}, "upsample=0 must be >= 1"),
    ],
)
def test_bad_settings_name_the_key(settings, message):
    with pytest.raises(ValueError, match=message):
        GroundContactConfig(**settings)


def test_the_agent_sets_inference_settings_only():
    cfg = contact_config()
    out = with_inference_settings(cfg, {"ground_contact": {"stop_threshold": 0.4}}, "run/last.ckpt")
    assert (
        out["ground_contact"]["stop_threshold"] == 0.4 and cfg["ground_contact"].get("stop_threshold") is None
    )
    assert out["ground_contact"]["ground_z"] == -1.84
    with pytest.raises(
        ValueError, match=r"uad_model: \['ground_contact.ground_z'\] would change the architecture"
    ):
        with_inference_settings(cfg, {"ground_contact": {"ground_z": 0.0}}, "run/last.ckpt")


def test_a_fine_tune_adds_the_head_to_a_checkpoint_without_it(tmp_path):
    from uad.lit import UADLitModule
    from uad.train import init_weights

    base = toy_config()
    torch.manual_seed(0)
    source = UADLitModule(base)
    path = tmp_path / "base.ckpt"
    torch.save({"hyper_parameters": {"model": base}, "state_dict": source.state_dict()}, path)
    target = UADLitModule(contact_config())
    init_weights(target, str(path), contact_config())
    for name, value in source.model.state_dict().items():
        assert torch.equal(target.model.state_dict()[name], value), name
    assert target.model.contact is not None
    with pytest.raises(ValueError, match=r"its model config differs:\n  model.channels"):
        other = {**contact_config(), "channels": 16}
        init_weights(UADLitModule(other), str(path), other)


def test_the_release_drives_the_unstopped_plan_after_holding_a_standing_car():
    from uad.closed_loop.stop_release import StopRelease

    release = StopRelease(hold_ticks=3, creep_ticks=2)
    cut, free = np.zeros((6, 2)), np.ones((6, 2))
    chosen = [release.choose(cut, free, speed=0.0) for _ in range(7)]
    # held 3 ticks (the third gives way), creeps 2, then the stop holds again
    assert [c is free for c in chosen] == [False, False, True, True, False, False, True]
    release.reset()
    moving = [release.choose(cut, free, speed=2.0) for _ in range(5)]  # a car still moving is not stuck
    assert not any(c is free for c in moving)
    assert release.choose(free, free, speed=0.0) is free  # nothing cut: nothing to hold


def test_a_bad_release_names_its_fields():
    from uad.closed_loop.stop_release import StopRelease

    with pytest.raises(ValueError, match="uad_stop_release: hold_ticks=0 and creep_ticks=4 must be >= 1"):
        StopRelease(hold_ticks=0)


def _check_script():
    import importlib.util

    from train_helpers import REPO

    spec = importlib.util.spec_from_file_location("gcc", REPO / "scripts" / "ground_contact_check.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_calibration_takes_the_highest_threshold_that_cuts_the_share():
    """The rule of `ground_contact_check.py --calibrate` and of drive.yaml: the cut share falls as the
    threshold rises, and the threshold kept is the highest whose share inside 1 s still reaches the one
    asked for."""
    from uad.closed_loop.stop_calibration import CALIBRATION_GRID, calibrated_threshold

    assert CALIBRATION_GRID[0] == 0.05 and CALIBRATION_GRID[-1] == 0.95 and len(CALIBRATION_GRID) == 19
    shares = [0.40, 0.21, 0.13, 0.07, 0.05, 0.0]
    thresholds = [0.1, 0.2, 0.3, 0.35, 0.4, 0.5]
    assert calibrated_threshold(thresholds, shares, 0.05) == 0.4
    assert calibrated_threshold(thresholds, shares, 0.06) == 0.35
    assert calibrated_threshold(thresholds, shares, 0.5) is None
    with pytest.raises(SystemExit, match="--calibrate 1.5 must be a share in"):
        _check_script().main(["--run", "x", "--calibrate", "1.5"])


def test_drive_settings_fill_what_the_command_line_leaves_unset(tmp_path):
    """drive.yaml's threshold and release apply where the drive's command line sets none; a threshold
    calibrated on another checkpoint of the run is not applied; bad files and nodes are named."""
    from omegaconf import OmegaConf

    from uad.closed_loop.drive_settings import apply_drive_settings, drive_config, read_drive_settings

    release = {"hold_ticks": 20, "creep_ticks": 4}
    settings = {"stop_threshold": 0.3, "stop_release": release, "checkpoint": "last.ckpt"}
    assert apply_drive_settings(settings, {}, None) == ({"ground_contact": {"stop_threshold": 0.3}}, release)
    mine = {"ground_contact": {"stop_threshold": 0.5}}
    assert apply_drive_settings(settings, mine, {"hold_ticks": 2, "creep_ticks": 1}) == (
        mine,
        {"hold_ticks": 2, "creep_ticks": 1},
    )
    (tmp_path / "checkpoints").mkdir()
    OmegaConf.save(OmegaConf.create(settings), tmp_path / "drive.yaml")
    assert read_drive_settings(str(tmp_path / "checkpoints" / "last.ckpt")) == settings
    assert "stop_threshold" not in read_drive_settings(str(tmp_path / "checkpoints" / "epoch=3.ckpt"))
    assert read_drive_settings(str(tmp_path / "elsewhere" / "checkpoints" / "last.ckpt")) == {}
    OmegaConf.save(OmegaConf.create({"stop_treshold": 0.3}), tmp_path / "drive.yaml")
    with pytest.raises(ValueError, match=r"drive.yaml: unknown key\(s\) \['stop_treshold'\]"):
        read_drive_settings(str(tmp_path / "checkpoints" / "last.ckpt"))
    with pytest.raises(ValueError, match=r"drive: unknown key\(s\) \['stop_calibrate'\]"):
        drive_config({"stop_calibrate": 0.05})
    with pytest.raises(ValueError, match=r"drive.stop_calibration=5.0 must be a share in \(0, 1\)"):
        drive_config({"stop_calibration": 5.0})
    with pytest.raises(ValueError, match="uad_stop_release: hold_ticks=0"):
        drive_config({"stop_release": {"hold_ticks": 0, "creep_ticks": 4}})
