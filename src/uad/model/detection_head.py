"""Optional 3D detection head on F_b (the paper's Tab. 8): CenterPoint-style, one cell per object centre.

The paper adds it to show that UAD can carry a 3D task when cheap 3D boxes exist (an offline collision
check needs predicted boxes); it finds no planning gain. It is the only part of the model that reads
3D manual labels: `gt_boxes_3d` (planning frame, x y z l w h yaw; label = fine class of
`uad.classes.CLASSES`) supervises it in training, and it is built only with
`model.detection_head.enabled=true`. Inference reads nothing but F_b.

Outputs per BEV cell (grid of DESIGN.md §2, row i <-> y, column j <-> x): heatmap logits of the class
groups (`uad.classes.GROUPS`: vehicle, pedestrian, barrier) and an 8-value box code (dx, dy: centre
offset from the cell centre in cells; z in m; log l, log w, log h; sin yaw, cos yaw). Targets follow
CenterNet/CenterPoint: a Gaussian peak of value 1 at each box's centre cell, radius from the box's
footprint in cells (`gaussian_radius`), the max where Gaussians of one class overlap.
"""

from __future__ import annotations

import torch
from torch import nn

from uad.classes import CLASS_GROUP_INDEX, GROUPS
from uad.geometry import BevGrid, point_to_cell
from uad.model.config import DetectionHeadConfig

BOX_CODE = ("dx", "dy", "z", "log_l", "log_w", "log_h", "sin_yaw", "cos_yaw")


class DetectionHead(nn.Module):
    def __init__(self, cfg: DetectionHeadConfig, channels: int, grid: BevGrid):
        super().__init__()
        self.cfg, self.grid = cfg, grid
        self.shared = nn.Sequential(nn.Conv2d(channels, channels, 3, padding=1), nn.ReLU(inplace=True))
        self.heatmap = nn.Conv2d(channels, len(GROUPS), 1)
        self.box = nn.Conv2d(channels, len(BOX_CODE), 1)
        nn.init.constant_(self.heatmap.bias, -2.19)  # CenterNet: start at a 0.1 foreground prior

    def forward(self, bev: torch.Tensor) -> dict:
        """F_b [B, C, Hb, Wb] -> det_heatmap [B, G, Hb, Wb] (logits), det_box [B, 8, Hb, Wb]."""
        x = self.shared(bev)
        return {"det_heatmap": self.heatmap(x), "det_box": self.box(x)}

    def targets(self, gt_boxes_3d: list[dict], device=None) -> dict:
        """heatmap [B, G, Hb, Wb], box [B, M, 8], index [B, M] (flat cell), mask [B, M] from the batch's
        `gt_boxes_3d` (M = most boxes inside the grid in any sample)."""
        per_sample = [self._sample_targets(b["boxes"].to(device), b["label"].to(device)) for b in gt_boxes_3d]
        m = max([len(t[2]) for t in per_sample] + [1])
        code = len(BOX_CODE)
        heat = torch.stack([t[0] for t in per_sample])
        box = torch.zeros(len(per_sample), m, code, device=heat.device)
        index = torch.zeros(len(per_sample), m, dtype=torch.long, device=heat.device)
        mask = torch.zeros(len(per_sample), m, dtype=torch.bool, device=heat.device)
        for b, (_, codes, cells) in enumerate(per_sample):
            box[b, : len(cells)], index[b, : len(cells)], mask[b, : len(cells)] = codes, cells, True
        return {"heatmap": heat, "box": box, "index": index, "mask": mask}

    def _sample_targets(self, boxes: torch.Tensor, label: torch.Tensor):
        """boxes [M, 7], label [M] -> heatmap [G, Hb, Wb], codes [M', 8], flat cells [M'] (in-grid boxes)."""
        g, s = self.grid, self.grid.cell_size
        row, col, inside = point_to_cell(boxes[:, :2], g)
        boxes, label, row, col = boxes[inside], label[inside], row[inside], col[inside]
        group = torch.tensor(CLASS_GROUP_INDEX, device=boxes.device)[label]  # (M,)
        radius = gaussian_radius(boxes[:, 3] / s, boxes[:, 4] / s, self.cfg.min_overlap)
        radius = radius.floor().clamp(min=self.cfg.min_radius)  # (M,)
        sigma = (2 * radius + 1) / 6
        ii = torch.arange(g.size, device=boxes.device)
        di = (ii[None, :, None] - row[:, None, None]).float()  # (M, H, 1)
        dj = (ii[None, None, :] - col[:, None, None]).float()  # (M, 1, W)
        r = radius[:, None, None]
        gauss = torch.exp(-(di**2 + dj**2) / (2 * sigma[:, None, None] ** 2))
        gauss = gauss * ((di.abs() <= r) & (dj.abs() <= r))  # (M, H, W), CenterNet's window
        heat = torch.zeros(len(GROUPS), g.size, g.size, device=boxes.device)
        for k in group.unique().tolist():  # overlapping Gaussians of one class: their max
            heat[k] = gauss[group == k].amax(0)
        cx = (boxes[:, 0] + g.half_range) / s - (col + 0.5)
        cy = (boxes[:, 1] + g.half_range) / s - (row + 0.5)
        size = boxes[:, 3:6].clamp(min=1e-2).log()
        yaw = boxes[:, 6]
        codes = torch.stack([cx, cy, boxes[:, 2], *size.unbind(1), yaw.sin(), yaw.cos()], 1)  # (M, 8)
        return heat, codes, row * g.size + col

    def decode(self, out: dict, top_k: int = 50, threshold: float = 0.3) -> list[dict]:
        """Boxes per sample from the outputs: {"boxes" [N, 7] (x y z l w h yaw), "score" [N], "group" [N]}
        of the cells that are a 3x3 local maximum of their class heatmap, scoring >= threshold."""
        heat = torch.sigmoid(out["det_heatmap"])  # (B, G, H, W)
        peak = heat == nn.functional.max_pool2d(heat, 3, stride=1, padding=1)
        scores = (heat * peak).flatten(1)  # (B, G*H*W)
        g, s, cells = self.grid, self.grid.cell_size, self.grid.size**2
        result = []
        for b in range(heat.shape[0]):
            score, flat = scores[b].topk(min(top_k, scores.shape[1]))
            keep = score >= threshold
            score, flat = score[keep], flat[keep]
            group, cell = flat // cells, flat % cells
            row, col = cell // g.size, cell % g.size
            code = out["det_box"][b].flatten(1)[:, cell].T  # (N, 8)
            x = (col + 0.5 + code[:, 0]) * s - g.half_range
            y = (row + 0.5 + code[:, 1]) * s - g.half_range
            yaw = torch.atan2(code[:, 6], code[:, 7])
            boxes = torch.stack([x, y, code[:, 2], *code[:, 3:6].exp().unbind(1), yaw], 1)
            result.append({"boxes": boxes, "score": score, "group": group})
        return result


def gaussian_radius(length: torch.Tensor, width: torch.Tensor, min_overlap: float = 0.1) -> torch.Tensor:
    """CenterNet's radius (in the units of length/width) within which a corner shift keeps the box's
    IoU >= min_overlap: the smallest root of its three quadratics (CenterPoint's `gaussian_radius`)."""
    h, w, o = length, width, min_overlap
    b1, c1 = h + w, w * h * (1 - o) / (1 + o)
    r1 = (b1 + torch.sqrt(b1**2 - 4 * c1)) / 2
    b2, c2 = 2 * (h + w), (1 - o) * w * h
    r2 = (b2 + torch.sqrt(b2**2 - 16 * c2)) / 2
    a3, b3, c3 = 4 * o, -2 * o * (h + w), (o - 1) * w * h
    r3 = (b3 + torch.sqrt(b3**2 - 4 * a3 * c3)) / 2
    return torch.minimum(torch.minimum(r1, r2), r3)
