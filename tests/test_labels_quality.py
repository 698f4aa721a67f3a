"""Label-quality counting and the mask benchmark entry point."""

import torch

from label_rig import rig_scene
from uad.benchmarks.labels import main as benchmark_main
from uad.geometry import BevGrid, SectorPartition
from uad.labels import GT2DBoxes, PretextLabeler, sector_labels
from uad.labels.quality import MISS_CAUSES, SectorCounts, footprint_points, gt_sectors, miss_causes


def test_gt2d_labels_recall_every_sector_of_projected_boxes():
    gen = torch.Generator().manual_seed(3)
    n = 25
    radius = 8 + torch.rand(n, generator=gen) * 35
    angle = torch.rand(n, generator=gen) * 2 * torch.pi
    boxes = torch.stack(
        [
            radius * torch.cos(angle),
            radius * torch.sin(angle),
            torch.full((n,), -1.0),
            torch.full((n,), 4.0),
            torch.full((n,), 1.8),
            torch.full((n,), 1.5),
            torch.rand(n, generator=gen) * 3,
        ],
        dim=1,
    )
    sample = rig_scene(boxes)
    partition = SectorPartition(BevGrid(100, 51.2), 4)
    target = gt_sectors(sample, partition)
    labeler = PretextLabeler(GT2DBoxes(), rule_filter=False, bev_size=100, half_range=51.2)
    predicted = sector_labels(labeler(sample)["bev_mask"], partition) > 0
    counts = SectorCounts()
    counts.add(predicted, target)
    assert target.sum() > 15
    assert counts.recall >= 0.95
    assert counts.precision_tolerant > 0.5


def test_gt_sectors_skip_invisible_and_out_of_range_objects():
    partition = SectorPartition(BevGrid(50, 51.2), 4)
    sample = rig_scene(
        torch.tensor([[0.0, 20.0, -1.0, 4.0, 1.8, 1.5, 1.57], [0.0, 80.0, -1.0, 4.0, 1.8, 1.5, 0.0]])
    )
    target = gt_sectors(sample, partition)
    assert target.nonzero().flatten().tolist() == [21, 22, 23]  # 90 deg +- atan(0.9 / 18) = 2.9 deg
    sample["gt_boxes_2d"]["visible"][:] = 0.0
    assert not gt_sectors(sample, partition).any()
    assert footprint_points(torch.tensor([[1.0, 2.0, 0.0, 4.0, 2.0, 1.0, 0.0]])).shape == (1, 25, 2)


def _labels(sample, size: int, pillar_heights=(-1.5, -0.5, 0.5, 1.5, 2.5)):
    """(partition, labeler output, predicted [K], target [K], miss causes) of gt2d without the rule filter."""
    partition = SectorPartition(BevGrid(size, 32.0), 4)
    labeler = PretextLabeler(
        GT2DBoxes(), rule_filter=False, bev_size=size, half_range=32.0, pillar_heights=pillar_heights
    )
    out = labeler(sample)
    predicted, target = sector_labels(out["bev_mask"], partition) > 0, gt_sectors(sample, partition)
    causes = miss_causes(sample, out["rois"], partition, labeler.pillar_heights, predicted, target)
    assert sum(causes[c] for c in MISS_CAUSES) == int((target & ~predicted).sum())
    return predicted, target, causes


def test_miss_causes_name_why_perfect_boxes_miss_a_sector():
    """A car 16.6 m away reaches sector 28 only by a sliver: 4 m cells (16 x 16) miss it, 2 m cells do
    not; pillars above the objects miss them all; a bus longer than its one camera's view is missed
    at its ends; a box over the grid's corner reaches sector 9 only beyond the grid."""
    sample = rig_scene(
        torch.tensor([[1.0, 6.0, -1.0, 0.6, 0.6, 1.7, 0.0], [-9.0, 14.0, -1.0, 4.0, 1.8, 1.5, 0.3]])
    )
    predicted, target, causes = _labels(sample, 16)
    assert (target & ~predicted).nonzero().flatten().tolist() == [28]
    assert causes["between cell centres"] == 1 and causes["next to a label"] == 1
    predicted, target, causes = _labels(sample, 32)
    assert torch.equal(predicted & target, target) and causes["between cell centres"] == 0
    predicted, target, causes = _labels(sample, 32, pillar_heights=(1.5, 2.5))
    assert not predicted.any() and causes["between pillar heights"] == int(target.sum()) == 7
    bus = rig_scene(torch.tensor([[0.0, 12.0, -1.0, 20.0, 2.0, 1.5, 0.0]]))
    assert bus["gt_boxes_2d"]["cam"].tolist() == [0]
    bus["lidar2img"] = bus["lidar2img"][:, :1]  # the only camera that has its box
    predicted, target, causes = _labels(bus, 32)
    assert causes["outside every camera"] == 4 and causes["other"] == 0
    corner = rig_scene(torch.tensor([[31.0, 31.0, -1.0, 6.0, 6.0, 1.5, 0.0]]))  # past the grid's corner
    predicted, target, causes = _labels(corner, 16)
    assert (target & ~predicted).nonzero().flatten().tolist() == [9] and causes["outside the BEV range"] == 1


def test_sector_counts():
    c = SectorCounts()
    c.add(torch.tensor([1, 1, 0, 0, 1, 0]), torch.tensor([1, 0, 1, 0, 0, 0]))
    assert (c.tp, c.fp, c.fn, c.fp_tol) == (1, 2, 1, 1)
    assert c.recall == 0.5 and abs(c.precision - 1 / 3) < 1e-9 and abs(c.precision_tolerant - 2 / 3) < 1e-9


def test_label_benchmark_prints_a_table():
    table = benchmark_main(["--repeats", "1", "--rois", "5"])
    assert "| 50x50 | cpu |" in table and "| 200x200 | cpu |" in table
