"""`model.planner.path_read`: the plan head reads F_b at the prior plan's waypoints. The read lands
on the right cells, turns with the direction-aware views, reaches the plan, and needs a prior."""

from __future__ import annotations

import math

import pytest
import torch

from test_plan_prior import planning_inputs
from uad.geometry import BevGrid, features_at_points, rotate_points
from uad.model import UAD
from uad.model.direction_aware import rotate_features
from uad.model.example_batch import example_batch, toy_config

GRID = BevGrid(size=8, half_range=8.0)  # 2 m cells, centres at -7, -5, ..., 7


def test_read_lands_on_the_cell_centre_interpolates_between_and_is_zero_off_the_grid():
    bev = torch.zeros(1, 3, 8, 8)
    bev[0, :, 5, 2] = torch.tensor([1.0, 2.0, 3.0])  # row 5 = y 3 m (forward), column 2 = x -3 m
    points = torch.tensor([[[-3.0, 3.0], [-2.0, 3.0], [-3.0, 30.0]]])  # centre, half a cell right, off
    read = features_at_points(bev, points, GRID)
    assert read.shape == (1, 3, 3)
    torch.testing.assert_close(read[0, 0], torch.tensor([1.0, 2.0, 3.0]))
    torch.testing.assert_close(read[0, 1], torch.tensor([0.5, 1.0, 1.5]))  # bilinear: half of the cell
    assert read[0, 2].abs().sum() == 0


@pytest.mark.parametrize("degrees", [90, 180, 270])
def test_read_turns_with_the_rotated_views(degrees):
    torch.manual_seed(0)
    bev = torch.randn(2, 4, 8, 8)
    points = torch.rand(2, 6, 2) * 12 - 6
    rotated = features_at_points(
        rotate_features(bev, degrees), rotate_points(points, math.radians(degrees)), GRID
    )
    torch.testing.assert_close(rotated, features_at_points(bev, points, GRID), rtol=0, atol=1e-5)


def path_read_config(**planner) -> dict:
    return toy_config(
        use_ego_status=True,
        planner={"heads": 2, "prior": "ego_state_mlp", "path_read": True, **planner},
    )


def test_path_read_needs_a_prior():
    with pytest.raises(ValueError, match="path_read=true reads F_b along .* it needs model.planner.prior"):
        UAD(toy_config(use_ego_status=True, planner={"heads": 2, "path_read": True}))


def test_the_plan_reads_the_cells_under_the_prior_waypoints_and_starts_at_the_prior():
    torch.manual_seed(0)
    model = UAD(path_read_config())
    model.fit_plan_prior(planning_inputs(), seed=5)
    batch = example_batch(batch_size=2, image_hw=(64, 112), bev_size=20, seed=1)
    model.eval()
    with torch.no_grad():
        out = model(batch)
        prior = model.plan_prior(batch)
    torch.testing.assert_close(out["traj"], prior, rtol=0, atol=1e-5)  # zero-init correction

    with torch.no_grad():
        model.planner.regression[-1].weight.fill_(0.1)
    c, s = model.config.channels, model.config.bev_size
    bev = torch.randn(2, c, s, s, requires_grad=True)
    queries = torch.randn(2, model.config.num_steps, model.sectors.num_tokens, c)  # not read from bev
    traj = model.plan(queries, batch["command"], batch["ego_status"], prior=prior, bev=bev)["traj"]
    traj.sum().backward()
    touched = bev.grad.abs().sum(1) > 0  # (B, Hb, Wb): cells the plan depends on
    grid = model.grid
    near = torch.zeros_like(touched)
    for i in range(2):
        for x, y in prior[i].tolist():  # the bilinear footprint: cells within one cell of the waypoint
            col = (torch.arange(s) + 0.5) * grid.cell_size - grid.half_range
            near[i] |= ((col[:, None] - y).abs() < grid.cell_size) & ((col[None] - x).abs() < grid.cell_size)
    assert touched.any()
    assert not (touched & ~near).any()  # nothing away from the prior's path reaches the plan
