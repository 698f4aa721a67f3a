"""Figures for a human: cameras with ROIs, sector objectness as a pseudo-BEV, planned vs GT trajectory."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import torch  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from uad.classes import GROUPS  # noqa: E402
from uad.data.batch import denormalize_images  # noqa: E402
from uad.geometry import COMMAND_NAMES  # noqa: E402

GROUP_COLOURS = ("tab:orange", "tab:red", "tab:cyan")


def draw_cameras(axes, images: torch.Tensor, rois: dict | None, names=None) -> None:
    """images [Ncam, 3, H, W] normalised; rois with boxes in pixels of these images; names [Ncam]."""
    rgb = denormalize_images(images.float()).permute(0, 2, 3, 1).cpu().numpy()
    for cam, ax in enumerate(axes):
        ax.imshow(rgb[cam])
        ax.set_title(names[cam] if names is not None else f"camera {cam}", fontsize=7)
        ax.axis("off")
        if rois is None:
            continue
        for box, label, score in zip(
            rois["boxes"][rois["cam"] == cam].tolist(),
            rois["label"][rois["cam"] == cam].tolist(),
            rois["score"][rois["cam"] == cam].tolist(),
        ):
            x0, y0, x1, y1 = box
            colour = GROUP_COLOURS[label % len(GROUP_COLOURS)]
            ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, lw=0.8, ec=colour))
            ax.text(x0, y0, f"{GROUPS[label][:3]} {score:.2f}", fontsize=4, color=colour)


def pseudo_bev(sector_values: torch.Tensor, cell_sector: torch.Tensor, size: int) -> torch.Tensor:
    """Paint every BEV cell with the value of its sector: [K] -> [size, size] (row y, col x)."""
    return sector_values.detach().float().cpu()[cell_sector.cpu()].reshape(size, size)


def draw_bev(ax, grid_values: torch.Tensor, half_range: float, title: str) -> None:
    extent = (-half_range, half_range, -half_range, half_range)
    ax.imshow(grid_values.numpy(), origin="lower", extent=extent, cmap="magma", vmin=0, vmax=1)
    ax.plot([0], [0], marker="^", color="lime", markersize=5)
    ax.set_title(title, fontsize=8)
    ax.tick_params(labelsize=6)


def draw_trajectories(ax, pred: torch.Tensor, gt: torch.Tensor, mask: torch.Tensor, command: int) -> None:
    """Trajectories [T, 2] in the planning frame (x right, y forward), GT masked steps hidden."""
    gt = gt[mask > 0].cpu()
    ax.plot(gt[:, 0], gt[:, 1], "o-", color="tab:green", label="GT", ms=3)
    ax.plot(pred[:, 0].cpu(), pred[:, 1].cpu(), "x--", color="tab:blue", label="plan", ms=3)
    ax.plot([0], [0], marker="^", color="k")
    reach = max(5.0, float(torch.cat([gt.abs().flatten(), pred.abs().flatten().cpu()]).max()) + 2.0)
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach / 4, reach * 1.5)
    ax.set_aspect("equal")
    ax.set_title(f"command: {COMMAND_NAMES[command]}", fontsize=8)
    ax.legend(fontsize=6)
    ax.tick_params(labelsize=6)


def prediction_figure(batch: dict, outputs: dict, index: int, model):
    """One validation sample: the rig's cameras with ROIs; predicted vs GT objectness; planned vs GT path.

    Sector (or cell) values are painted onto the BEV cells they cover: the paper's pseudo-BEV view.
    """
    fig = plt.figure(figsize=(12, 6), dpi=100)
    n = batch["images"].shape[2]
    cams = [fig.add_subplot(3, max(n, 6), i + 1) for i in range(n)]  # one row: N cameras (6 slots at least)
    names = batch["meta"][index].get("camera_names") if "meta" in batch else None
    rois = batch["rois"][index] if "rois" in batch else None
    draw_cameras(cams, batch["images"][index, -1], rois, names)
    size, half_range = model.grid.size, model.grid.half_range
    if "objectness" in outputs and "bev_mask" in batch:
        prob = torch.sigmoid(outputs["objectness"][index].float())
        target = model.objectness_targets(batch["bev_mask"][index : index + 1])[0]
        cell_token = model.sectors.cell_token
        draw_bev(
            fig.add_axes((0.05, 0.05, 0.28, 0.55)),
            pseudo_bev(prob, cell_token, size),
            half_range,
            "predicted",
        )
        draw_bev(
            fig.add_axes((0.36, 0.05, 0.28, 0.55)),
            pseudo_bev(target, cell_token, size),
            half_range,
            "pseudo-label",
        )
    draw_trajectories(
        fig.add_axes((0.69, 0.05, 0.28, 0.55)),
        outputs["traj"][index].detach().float(),
        batch["gt_traj"][index],
        batch["gt_traj_mask"][index],
        int(batch["command"][index]),
    )
    return fig
