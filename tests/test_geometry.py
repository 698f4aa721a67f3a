"""Pins the frame conventions of DESIGN.md §2: rotations, sectors, commands, rasters."""

import math

import pytest
import torch

from uad.geometry import (
    LEFT,
    RIGHT,
    STRAIGHT,
    BevGrid,
    SectorPartition,
    angular_labels,
    boundary_outline,
    command_from_trajectory,
    direction_labels,
    num_sectors,
    point_to_cell,
    rasterize_boxes,
    rasterize_polygons,
    rotate_bev,
    rotate_points,
    sector_of_points,
)


@pytest.mark.parametrize("angle", [90, 180, 270])
def test_rotating_points_and_rasters_agree(angle):
    grid = BevGrid(size=40, half_range=20.0)
    points = torch.tensor([[3.1, 7.7], [-12.2, 4.4], [5.5, -15.3]])
    raster = torch.zeros(grid.size, grid.size)
    row, col, _ = point_to_cell(points, grid)
    raster[row, col] = torch.arange(1, 4).float()
    rotated_raster = rotate_bev(raster, angle)
    row_r, col_r, inside = point_to_cell(rotate_points(points, math.radians(angle)), grid)
    assert inside.all()
    assert torch.equal(rotated_raster[row_r, col_r], torch.arange(1, 4).float())
    assert rotated_raster.sum() == raster.sum()


def test_rotate_bev_four_quarter_turns_is_identity():
    bev = torch.randn(2, 3, 8, 8)
    out = bev
    for _ in range(4):
        out = rotate_bev(out, 90)
    assert torch.equal(out, bev)
    assert torch.equal(rotate_bev(rotate_bev(bev, 90), 270), bev)


def test_rotate_bev_rejects_non_quarter_angles_and_non_square():
    with pytest.raises(ValueError, match="multiples of 90"):
        rotate_bev(torch.zeros(4, 4), 45)
    with pytest.raises(ValueError, match="square"):
        rotate_bev(torch.zeros(4, 5), 90)


def test_sector_angles_count_counter_clockwise_from_right():
    pts = torch.tensor([[1.0, 0.01], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0], [1.0, -0.01]])
    assert sector_of_points(pts, 4).tolist() == [0, 22, 45, 67, 89]


@pytest.mark.parametrize("theta", [1, 2, 4, 8, 15, 30])
def test_every_cell_in_exactly_one_sector(theta):
    grid = BevGrid(size=50, half_range=51.2)
    part = SectorPartition(grid, theta)
    cells = part.index[part.valid]
    assert part.num_sectors == 360 // theta
    assert cells.numel() == grid.size**2
    assert torch.equal(torch.sort(cells).values, torch.arange(grid.size**2))


def test_partition_gather_equals_naive_loop_and_scatter_inverts():
    grid = BevGrid(size=12, half_range=6.0)
    part = SectorPartition(grid, 30)
    bev = torch.randn(2, 5, 12, 12)
    angular = part.gather(bev)
    xy = grid.cell_xy().reshape(-1, 2)
    sectors = sector_of_points(xy, 30)
    for k in range(part.num_sectors):
        cells = torch.nonzero(sectors == k).flatten()
        got = angular[:, k, : cells.numel()]
        want = bev.flatten(2)[:, :, cells].transpose(1, 2)
        assert torch.equal(torch.sort(got, dim=1).values, torch.sort(want, dim=1).values)
        assert (angular[:, k, cells.numel() :] == 0).all()
    assert torch.equal(part.scatter(angular), bev)


def test_theta_must_divide_360():
    with pytest.raises(ValueError, match="theta=7"):
        num_sectors(7)


def test_angular_labels_take_any_positive_cell():
    grid = BevGrid(size=10, half_range=5.0)
    part = SectorPartition(grid, 90)
    mask = torch.zeros(10, 10, dtype=torch.uint8)
    mask[8, 8] = 1  # x > 0, y > 0: first quadrant
    assert angular_labels(mask, part.cell_sector, part.num_sectors).tolist() == [1, 0, 0, 0]


def test_command_rule():
    traj = torch.zeros(4, 6, 2)
    traj[0, :, 0] = torch.linspace(0, 3, 6)
    traj[1, :, 0] = -torch.linspace(0, 3, 6)
    traj[2, :, 0] = 1.0
    mask = torch.ones(4, 6)
    traj[3, 5, 0] = 5.0
    mask[3, 3:] = 0  # the large x is in a masked step; last valid x is 0
    assert command_from_trajectory(traj, mask).tolist() == [RIGHT, LEFT, STRAIGHT, STRAIGHT]
    assert command_from_trajectory(traj, torch.zeros(4, 6)).tolist() == [STRAIGHT] * 4


def test_direction_labels_use_delta():
    traj = torch.tensor([[[1.2, 1.0], [-1.2, 2.0], [1.19, 3.0], [-1.19, 4.0]]])
    assert direction_labels(traj, 1.2).tolist() == [[RIGHT, LEFT, STRAIGHT, STRAIGHT]]


def test_rasterize_box_with_yaw():
    grid = BevGrid(size=200, half_range=50.0)
    # a 4 m x 2 m car 10 m ahead heading forward (+y): long along y
    occ = rasterize_boxes(torch.tensor([[0.0, 10.0, 4.0, 2.0, math.pi / 2]]), grid)
    rows, cols = torch.nonzero(occ, as_tuple=True)
    centers = grid.centers()
    assert centers[cols].abs().max() <= 1.0 and centers[rows].min() >= 8.0 and centers[rows].max() <= 12.0
    assert occ.sum() == 8 * 4  # 4 m / 0.5 m rows x 2 m / 0.5 m columns


def test_polygon_raster_and_outline():
    grid = BevGrid(size=20, half_range=10.0)
    square = [[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]]
    filled = rasterize_polygons([square], grid)
    assert filled.sum() == 100  # centres at -4.5 .. 4.5 on a 1 m grid
    outline = boundary_outline(filled)
    assert outline.sum() < filled.sum() and not outline[10, 10]
    assert (outline & ~filled).sum() == 0
