"""Render one sample to a PNG: the rig's cameras with GT 2D boxes (and ROIs when a labeler is
configured), and a BEV panel with the road, actors, ego, GT trajectory (and the BEV mask M).

    python scripts/preview.py data=synthetic out=preview.png [split=val index=10] [labels=...]
"""

from __future__ import annotations

import math

import hydra
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon, Rectangle  # noqa: E402
from omegaconf import DictConfig  # noqa: E402

from uad.classes import CLASS_TO_GROUP, CLASSES, GROUPS  # noqa: E402
from uad.data.batch import denormalize_images  # noqa: E402
from uad.geometry import COMMAND_NAMES  # noqa: E402

GROUP_COLOURS = {"vehicle": "tab:blue", "pedestrian": "tab:red", "barrier": "tab:orange"}
LAYOUT = ("CAM_FRONT_LEFT", "CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_BACK_LEFT", "CAM_BACK", "CAM_BACK_RIGHT")


def _footprint(x, y, length, width, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]]) * [length / 2, width / 2]
    return local @ np.array([[c, s], [-s, c]]) + [x, y]


def draw_cameras(fig, grid, sample):
    images = denormalize_images(sample["images"][-1]).permute(0, 2, 3, 1).numpy()  # (N, H, W, 3)
    boxes = sample["gt_boxes_2d"]
    rois = sample.get("rois")
    names = list(sample["meta"]["camera_names"])
    # the nuScenes layout (fronts on top) for the cameras it names, then the rig's others in its order
    order = [n for n in LAYOUT if n in names] + [n for n in names if n not in LAYOUT]
    for k, name in enumerate(order):
        cam = names.index(name)
        ax = fig.add_subplot(grid[k // 3, k % 3])
        ax.imshow(images[cam])
        for box, label, vis in zip(
            boxes["boxes"][boxes["cam"] == cam],
            boxes["label"][boxes["cam"] == cam],
            boxes["visible"][boxes["cam"] == cam],
        ):
            x0, y0, x1, y1 = box.tolist()
            colour = GROUP_COLOURS[CLASS_TO_GROUP[CLASSES[int(label)]]]
            ax.add_patch(
                Rectangle(
                    (x0, y0), x1 - x0, y1 - y0, fill=False, lw=0.8, ec=colour, alpha=0.3 + 0.7 * float(vis)
                )
            )
        if rois is not None:
            for box, label in zip(rois["boxes"][rois["cam"] == cam], rois["label"][rois["cam"] == cam]):
                x0, y0, x1, y1 = box.tolist()
                ec = GROUP_COLOURS[GROUPS[int(label)]]
                ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, lw=1.0, ls="--", ec=ec))
        ax.set_title(name, fontsize=7)
        ax.axis("off")


def draw_bev(ax, sample, dataset, bev_range):
    from uad.data.synthetic import targets  # the synthetic source also knows the road geometry

    meta = sample["meta"]
    scene_index = int(meta["scene"].rsplit("-", 1)[1])
    scene = dataset.scene(scene_index)
    pose = targets.ego_pose(scene, meta["frame"])
    if "bev_mask" in sample:
        half = getattr(getattr(dataset.labeler, "grid", None), "half_range", bev_range)
        ax.imshow(
            sample["bev_mask"].numpy(),
            origin="lower",
            extent=(-half, half, -half, half),
            cmap="Greens",
            alpha=0.5,
            zorder=1,
        )
    for poly in scene.road_polygons:
        ax.add_patch(Polygon(targets.to_frame(poly, pose), fc="0.75", ec="none", zorder=0))
    boxes = sample["gt_boxes_3d"]
    for box, label in zip(boxes["boxes"].tolist(), boxes["label"].tolist()):
        group = CLASS_TO_GROUP[CLASSES[label]]
        ax.add_patch(
            Polygon(
                _footprint(box[0], box[1], box[3], box[4], box[6]),
                fc=GROUP_COLOURS[group],
                ec="k",
                lw=0.3,
                zorder=2,
            )
        )
    ax.add_patch(
        Polygon(_footprint(0.0, 0.5, 4.084, 1.85, math.pi / 2), fc="limegreen", ec="k", lw=0.5, zorder=3)
    )
    traj = sample["gt_traj"][sample["gt_traj_mask"] > 0].numpy()
    ax.plot(np.r_[0.0, traj[:, 0]], np.r_[0.0, traj[:, 1]], "-o", color="magenta", ms=2, lw=1, zorder=4)
    ax.set_xlim(-bev_range, bev_range)
    ax.set_ylim(-bev_range, bev_range)
    ax.set_aspect("equal")
    ax.set_xlabel("x right (m)", fontsize=7)
    ax.set_ylabel("y forward (m)", fontsize=7)
    ax.tick_params(labelsize=6)
    handles = [Rectangle((0, 0), 1, 1, fc=GROUP_COLOURS[g]) for g in GROUPS]
    ax.legend(handles, GROUPS, fontsize=6, loc="lower right")
    command = COMMAND_NAMES[int(sample["command"])]
    ax.set_title(
        f"{meta['token']}  command: {command.upper()}\nspeed {meta['speed']:.1f} m/s, limited by: {meta['reason']}",
        fontsize=7,
    )


@hydra.main(config_path="../conf", config_name="preview", version_base="1.3")
def main(cfg: DictConfig) -> None:
    datamodule = hydra.utils.instantiate(cfg.data)
    role = {v: k for k, v in datamodule.splits.items()}.get(cfg.split, cfg.split)
    dataset = datamodule.dataset(role)
    sample = dataset[int(cfg.index)]
    fig = plt.figure(figsize=(13, 4.2), dpi=150)
    rows = max(1, -(-sample["images"].shape[1] // 3))  # three cameras a row
    grid = fig.add_gridspec(rows, 4, width_ratios=[1, 1, 1, 0.75], wspace=0.05, hspace=0.12)
    draw_cameras(fig, grid, sample)
    draw_bev(fig.add_subplot(grid[:, 3]), sample, dataset, float(cfg.bev_range))
    fig.savefig(cfg.out, bbox_inches="tight")
    print(f"wrote {cfg.out}")


if __name__ == "__main__":
    main()
