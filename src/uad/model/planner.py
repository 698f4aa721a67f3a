"""Direction-aware planner: T ego queries, a UniAD-style PlanHead and the direction head.

Ego query t attends to the angular queries Q_a^t of decoder step t (or to the BEV tokens in the
no-angular ablation). PlanHead: each ego feature is fused with a command embedding (and, with
`use_ego_status`, an ego-status embedding) by Linear-LayerNorm-ReLU, a regression MLP gives the
per-step displacement and the cumulative sum over time gives P_traj [B, T, 2] in metres. Ego status
is divided by fixed scales first (`EGO_STATUS_SCALE`: inputs of order one learn in few steps). With
`heading_token`, an embedding of the ego's heading in the view (cos r, sin r; r = 0 outside the
direction-aware views) is added to the ego queries, so a rotated view is not a guessing game.
With `target_point`, an embedding of the route's target point (planning frame, divided by
`TARGET_POINT_SCALE`) is fused the same way as ego status (off by default: not the paper's input).
With `planner.path_read`, step t also fuses an embedding of F_b read at the prior's waypoint t (the
features of where the prior would take the car; off by default: not the paper's head).
With `planner.brake_mode`, a second plan mode for braking and a classifier that picks it
(`uad.model.brake_mode`; off by default: not the paper's head).
`planner.activation=leaky_relu` swaps every ReLU of these MLPs for a leaky one: behind a plan prior the
last layer starts at zero, and the ReLU units of the regression MLP then die within a few hundred steps.
"""

from __future__ import annotations

import torch
from torch import nn

from uad.data.batch import EGO_STATUS_FIELDS
from uad.model.attention import MaskedCrossAttention
from uad.model.brake_mode import BrakeMode
from uad.model.can_bus import EGO_STATUS_SCALE
from uad.model.config import PlannerConfig

NUM_COMMANDS = 3
# model.planner.activation -> the hidden activation of every planner MLP
ACTIVATIONS = {"relu": nn.ReLU, "leaky_relu": nn.LeakyReLU}
TARGET_POINT_SCALE = 20.0  # m: the default look-ahead (uad.data.synthetic.target_point), inputs of order one


class Planner(nn.Module):
    def __init__(
        self,
        cfg: PlannerConfig,
        channels: int,
        steps: int,
        use_ego_status: bool,
        direction: bool,
        heading_token: bool = False,
        zero_init: bool = False,
        target_point: bool = False,
    ):
        super().__init__()
        act = ACTIVATIONS[cfg.activation]
        self.ego_queries = nn.Parameter(torch.randn(steps, channels) * 0.02)
        self.heading_embed = nn.Linear(2, channels) if heading_token else None
        self.register_buffer("ego_scale", torch.tensor(EGO_STATUS_SCALE), persistent=False)
        self.attn = MaskedCrossAttention(channels, cfg.heads)
        self.norm = nn.LayerNorm(channels)
        self.command_embed = nn.Embedding(NUM_COMMANDS, channels)

        def mlp(inputs: int, outputs: int) -> nn.Sequential:
            """Linear-act-Linear through C hidden units: every MLP of the head."""
            return nn.Sequential(nn.Linear(inputs, channels), act(inplace=True), nn.Linear(channels, outputs))

        def embedding(inputs: int, on: bool) -> nn.Module | None:
            """From `inputs` features to C: how each extra input of the head is fused."""
            return mlp(inputs, channels) if on else None

        def regression() -> nn.Sequential:
            """C -> a per-step displacement (m); a correction to a prior plan starts at zero, so
            training starts from the prior."""
            head = mlp(channels, 2)
            if zero_init:
                nn.init.zeros_(head[-1].weight)
                nn.init.zeros_(head[-1].bias)
            return head

        self.ego_embed = embedding(len(EGO_STATUS_FIELDS), use_ego_status)
        self.target_embed = embedding(2, target_point)
        self.path_embed = embedding(channels, cfg.path_read)
        fused = channels * (2 + int(use_ego_status) + int(target_point) + int(cfg.path_read))
        self.fuser = nn.Sequential(nn.Linear(fused, channels), nn.LayerNorm(channels), act(inplace=True))
        self.regression = regression()
        self.direction = nn.Linear(channels, 3) if direction else None  # not built when loss.dir = 0
        self.brake = BrakeMode(regression(), mlp(channels, 1)) if cfg.brake_mode else None

    def forward(
        self,
        queries: torch.Tensor,
        command: torch.Tensor,
        ego_status: torch.Tensor | None = None,
        heading: torch.Tensor | None = None,
        target_point: torch.Tensor | None = None,
        path_features: torch.Tensor | None = None,
    ):
        """queries [B, T, K, C] (Q_a^1..Q_a^T), command long [B], heading [B] radians (None = 0),
        target_point [B, 2] m, path_features [B, T, C] (F_b at the prior's waypoints)
        -> traj [B, T, 2], direction [B, T, 3] | None, and with `brake_mode` (braking plan [B, T, 2],
        braking logit [B]) | None."""
        b, t, _, c = queries.shape
        q = self.ego_queries[None].expand(b, -1, -1)  # (B, T, C)
        if self.heading_embed is not None:
            if heading is None:
                heading = queries.new_zeros(b)
            q = q + self.heading_embed(torch.stack([heading.cos(), heading.sin()], -1))[:, None]
        q = self.norm(q + self.attn(q[:, :, None], queries)[:, :, 0])  # ego query t <- Q_a^t
        parts = [q, self.command_embed(command)[:, None].expand(b, t, c)]
        if self.ego_embed is not None:
            if ego_status is None:
                raise KeyError("model.use_ego_status=true but the batch has no 'ego_status'")
            parts.append(self.ego_embed(ego_status / self.ego_scale)[:, None].expand(b, t, c))
        if self.target_embed is not None:
            if target_point is None:
                raise KeyError("model.use_target_point=true but the batch has no 'target_point'")
            parts.append(self.target_embed(target_point / TARGET_POINT_SCALE)[:, None].expand(b, t, c))
        if self.path_embed is not None:
            if path_features is None:
                raise KeyError("model.planner.path_read=true but no path features were read (no plan prior)")
            parts.append(self.path_embed(path_features))  # (B, T, C): step t reads waypoint t
        fused = self.fuser(torch.cat(parts, -1))  # (B, T, C)
        deltas = self.regression(fused)  # (B, T, 2) per-step displacement
        direction = None if self.direction is None else self.direction(q)
        brake = None if self.brake is None else self.brake(fused)
        return deltas.cumsum(1), direction, brake
