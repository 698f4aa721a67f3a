"""Time to build the BEV object mask M and the angular labels Y_obj per sample (DESIGN.md §9).

    python -m uad.benchmarks.labels [--rois 30] [--repeats 20] [--threads 1]

Six cameras (the ego-centred ring rig), random ROIs spread over the cameras, the default five pillar
heights and theta = 4 degrees; reports the median per sample on the CPU (thread count as in a
DataLoader worker) and, when there is one, on the accelerator.
"""

from __future__ import annotations

import argparse
import statistics
import time

import torch

from uad.geometry import BevGrid, SectorPartition
from uad.labels.angular import sector_labels
from uad.labels.bev_mask import bev_object_mask
from uad.labels.rig import ring_camera_rig

HEIGHT, WIDTH = 900, 1600  # nuScenes resolution; M's cost does not depend on it


def random_rois(num: int, gen: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
    side = torch.rand(num, 2, generator=gen) * torch.tensor([0.2 * WIDTH, 0.3 * HEIGHT]) + 10
    xy0 = torch.rand(num, 2, generator=gen) * (torch.tensor([WIDTH, HEIGHT]) - side)
    return torch.cat([xy0, xy0 + side], dim=1), torch.randint(6, (num,), generator=gen)


def time_one(size: int, num_rois: int, repeats: int, device: torch.device, theta: float = 4.0) -> float:
    """Median seconds per sample for M + Y_obj on a size x size grid."""
    grid = BevGrid(size, 51.2)
    partition = SectorPartition(grid, theta).to(device)
    lidar2img = ring_camera_rig(HEIGHT, WIDTH).to(device)
    gen = torch.Generator().manual_seed(0)
    times = []
    for i in range(repeats + 2):
        boxes, cam = random_rois(num_rois, gen)
        boxes, cam = boxes.to(device), cam.to(device)
        if device.type == "cuda":
            torch.cuda.synchronize()
        start = time.perf_counter()
        mask = bev_object_mask(boxes, cam, lidar2img, grid)
        labels = sector_labels(mask, partition)
        if device.type == "cuda":
            torch.cuda.synchronize()
        if i >= 2:  # warm-up
            times.append(time.perf_counter() - start)
        assert labels.shape == (partition.num_sectors,)
    return statistics.median(times)


def main(argv=None) -> str:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rois", type=int, default=30, help="ROIs per sample (over 6 cameras)")
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--threads", type=int, default=1, help="CPU threads (1 = a DataLoader worker)")
    args = parser.parse_args(argv)
    torch.set_num_threads(args.threads)
    devices = [torch.device("cpu")] + ([torch.device("cuda")] if torch.cuda.is_available() else [])
    lines = [
        f"M + Y_obj per sample: 6 cameras, {args.rois} ROIs, 5 pillar heights, theta 4 deg",
        "",
        "| BEV | device | threads | ms / sample |",
        "|---|---|---|---|",
    ]
    for size in (50, 200):
        for device in devices:
            ms = 1000 * time_one(size, args.rois, args.repeats, device)
            name = torch.cuda.get_device_name() if device.type == "cuda" else "cpu"
            threads = args.threads if device.type == "cpu" else "-"
            lines.append(f"| {size}x{size} | {name} | {threads} | {ms:.2f} |")
    table = "\n".join(lines)
    print(table)
    return table


if __name__ == "__main__":
    main()
