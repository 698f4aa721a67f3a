"""UAD: images -> BEV -> angular perception -> dreaming decoder -> direction-aware planner.

`forward(batch)` reads only `uad.data.batch.MODEL_INPUT_KEYS` and runs the stages in order
(`encode_images`, `encode_bev`, `partition`, `decode`, `plan`), so a benchmark can time each one.
`loss(batch, outputs)` adds the training-only direction-aware views: in training mode it rotates
F_b (returned by forward as `bev`) and reruns partition -> decode -> plan on each rotated view.
A term whose weight is 0 is neither computed nor is its head built (objectness for spat, the
Gaussian heads for drm, the direction head for dir; cons skips the comparison). The plan head is the
model's output, so imi = 0 only drops the term.

`model.detection_head.enabled` (Tab. 8, off by default: not built) adds a 3D detection head on F_b:
forward returns its maps, and loss adds L_det from `gt_boxes_3d` (3D labels) on the original view.
`model.ground_contact.enabled` (off by default: not built) adds the label-free ground-contact head on
F_b (`uad.model.ground_contact`): loss adds L_contact from the ROIs on the original view, and with a
`stop_threshold` evaluation and driving end each plan before the first contact on its path.
"""

from __future__ import annotations

import math

import torch
from torch import nn

from uad.data.batch import model_inputs
from uad.geometry import BevGrid, features_at_points, rotate_points
from uad.model import losses
from uad.model.angular import AngularPerception, Partition
from uad.model.backbone import Backbone
from uad.model.bev_encoder import BEVEncoder
from uad.model.brake_mode import brake_labels, brake_loss, select_mode
from uad.model.config import UADConfig
from uad.model.detection_head import DetectionHead
from uad.model.direction_aware import rotate_ego_status, rotate_features, view_targets
from uad.model.dreaming_decoder import DreamingDecoder
from uad.model.ego_status_noise import perturb_ego_status
from uad.model.ground_contact import GroundContactHead, stop_before_contact
from uad.model.plan_prior import PlanPrior
from uad.model.planner import Planner

TERMS = ("spat", "drm", "imi", "dir", "cons")


class UAD(nn.Module):
    def __init__(self, config: UADConfig | dict):
        super().__init__()
        cfg = config if isinstance(config, UADConfig) else UADConfig.from_dict(config)
        self.config = cfg
        c, w = cfg.channels, cfg.loss
        self.grid = BevGrid(cfg.bev_size, cfg.half_range)
        self.backbone = Backbone(cfg.backbone, c)
        self.bev_encoder = BEVEncoder(cfg.encoder, c, len(cfg.backbone.out_indices), self.grid)
        self.sectors = Partition(self.grid, cfg.theta, cfg.angular, c)
        self.angular = AngularPerception(cfg.perception, c, self.sectors.num_tokens, with_head=w.spat > 0)
        self.decoder = DreamingDecoder(cfg.decoder, c, cfg.num_steps, dream=w.drm > 0)
        self.planner = Planner(
            cfg.planner,
            c,
            cfg.num_steps,
            cfg.use_ego_status,
            direction=w.dir > 0,
            heading_token=cfg.augment.heading_token,
            zero_init=cfg.planner.prior is not None,
            target_point=cfg.use_target_point,
        )
        self.plan_prior = PlanPrior(cfg.planner.prior, cfg.num_steps) if cfg.planner.prior else None
        self._neighbours = self.sectors.neighbours(cfg.decoder.window)
        # built last, and only when on, so the other parameters initialise as without it
        self.detection = (
            DetectionHead(cfg.detection_head, c, self.grid) if cfg.detection_head.enabled else None
        )
        self.contact = (
            GroundContactHead(cfg.ground_contact, c, self.grid) if cfg.ground_contact.enabled else None
        )
        if cfg.channels_last:
            self.backbone.to(memory_format=torch.channels_last)
        if cfg.compile:
            self.backbone.compile()
            self.bev_encoder.compile()

    # ---- config carried by checkpoints -------------------------------------------------------
    @classmethod
    def from_dict(cls, d: dict) -> UAD:
        return cls(UADConfig.from_dict(d))

    def config_dict(self) -> dict:
        return self.config.to_dict()

    def check_config(self, d: dict) -> None:
        """Raise naming every key where `d` (e.g. a checkpoint's config) differs from this model's."""
        theirs, ours = _flatten(UADConfig.from_dict(d).to_dict()), _flatten(self.config_dict())
        diff = [
            f"{k}: {theirs.get(k)!r} != {ours.get(k)!r}"
            for k in sorted(set(ours) | set(theirs))
            if theirs.get(k) != ours.get(k)
        ]
        if diff:
            raise ValueError("model config mismatch (checkpoint != current): " + "; ".join(diff))

    # ---- stages ------------------------------------------------------------------------------
    def encode_images(self, images: torch.Tensor) -> list[torch.Tensor]:
        """images [B, Q, N, 3, H, W] -> L levels [B, Q, N, C, h, w]; history frames without gradient."""
        b, nq, n = images.shape[:3]
        current = self._backbone(images[:, -1].flatten(0, 1))  # L x (B*N, C, h, w)
        if nq == 1:
            return [f.view(b, 1, n, *f.shape[1:]) for f in current]
        with torch.no_grad():
            history = self._backbone(images[:, :-1].flatten(0, 2))  # L x (B*(Q-1)*N, C, h, w)
        return [
            torch.cat([h.view(b, nq - 1, n, *h.shape[1:]), f.view(b, 1, n, *f.shape[1:])], 1)
            for h, f in zip(history, current)
        ]

    def _backbone(self, frames: torch.Tensor) -> list[torch.Tensor]:
        if self.config.channels_last:
            frames = frames.contiguous(memory_format=torch.channels_last)
        return [f.contiguous() for f in self.backbone(frames)]

    def encode_bev(self, feats, lidar2img, ego_motion, image_hw, ego_status=None) -> torch.Tensor:
        """-> F_b [B, C, Hb, Wb] of the current (last) frame (ego_status is read only with the CAN bus)."""
        return self.bev_encoder(feats, lidar2img, ego_motion, image_hw, ego_status)

    def partition(self, bev: torch.Tensor) -> dict:
        """Angular partition + angular perception: F_a [B, K, N, C], Q_a [B, K, C], objectness [B, K]."""
        feats = self.sectors(bev)
        queries, logits = self.angular(feats, self.sectors.valid, self.sectors.encoding)
        return {"features": feats, "queries": queries, "objectness": logits}

    def decode(self, part: dict, return_features: bool = False) -> dict:
        """Dreaming decoder: queries [B, T, K, C] (Q_a^1..Q_a^T) and KL [B] when L_drm is on."""
        return self.decoder(
            part["queries"], part["features"], self.sectors.valid, self._neighbours, return_features
        )

    def fit_plan_prior(self, inputs: dict, seed: int) -> None:
        """Fit `model.planner.prior` on a split's planning inputs (no-op without a prior)."""
        if self.plan_prior is not None:
            self.plan_prior.fit(inputs, seed)

    def plan(
        self, queries, command, ego_status=None, heading=None, prior=None, target_point=None, bev=None
    ) -> dict:
        """bev F_b [B, C, Hb, Wb] is read at the prior's waypoints with `planner.path_read` (else unused)."""
        ego = ego_status if self.config.use_ego_status else None
        target = target_point if self.config.use_target_point else None
        path = None
        if self.config.planner.path_read and prior is not None:
            path = features_at_points(bev, prior.to(bev.dtype), self.grid)  # (B, T, C)
        traj, direction, brake = self.planner(queries, command, ego, heading, target, path)
        if prior is not None:
            traj = traj + prior.to(traj.dtype)  # (B, T, 2): the prior's plan + the head's correction
        if brake is None:
            return {"traj": traj, "direction": direction}
        brake_traj = brake[0] + prior.to(traj.dtype)  # (B, T, 2): the braking mode's plan
        # training imitates each mode on its own samples (`loss`); evaluation and driving pick one
        plan = traj if self.training else select_mode(traj, brake_traj, brake[1])
        return {"traj": plan, "direction": direction, "brake_traj": brake_traj, "brake_logit": brake[1]}

    def head(self, bev, command, ego_status=None, heading=None, prior=None, target_point=None) -> dict:
        """Everything after F_b; run once per view (heading [B]: the ego's heading in the view, radians;
        prior [B, T, 2]: the plan prior in the view's frame, or None; target_point [B, 2] in the view's
        frame, or None)."""
        part = self.partition(bev)
        dec = self.decode(part)
        out = {
            "objectness": part["objectness"],
            "kl": dec["kl"],
            "kl_sum": dec["kl_sum"] if self.config.decoder.free_nats else None,
            **self.plan(dec["queries"], command, ego_status, heading, prior, target_point, bev),
        }
        return {k: v for k, v in out.items() if v is not None}

    def forward(self, batch: dict) -> dict:
        x = model_inputs(batch)
        images = x["images"]
        if images.dim() != 6:
            raise ValueError(f"batch['images'] must be [B, Q, N, 3, H, W], got {tuple(images.shape)}")
        hw = tuple(images.shape[-2:])
        if self.config.image_size is not None and list(hw) != list(self.config.image_size):
            raise ValueError(
                f"batch['images'] are {list(hw)} (H, W) but model.image_size={self.config.image_size}"
            )
        bev = self.encode_bev(
            self.encode_images(images), x["lidar2img"], x["ego_motion"], hw, x.get("ego_status")
        )
        prior = None
        if self.plan_prior is not None:
            prior = self.plan_prior(x)  # (B, T, 2)
        out = self.head(
            bev, x["command"], x.get("ego_status"), prior=prior, target_point=x.get("target_point")
        )
        if self.detection is not None:
            out.update(self.detection(bev))
        if self.contact is not None:
            out["contact_logit"] = self.contact(bev)  # (B, G, Hb*u, Wb*u)
            stop = self.config.ground_contact
            if not self.training and stop.stop_threshold is not None:
                out["traj_unstopped"] = out["traj"]
                out["traj"], out["contact_free"] = stop_before_contact(
                    out["traj"],
                    self.contact.stop_map(out["contact_logit"]),
                    self.contact.grid,
                    stop.stop_threshold,
                    stop.stop_half_width,
                    stop.stop_margin,
                )
        if self.training:
            out["bev"] = bev
            if prior is not None:
                out["prior_traj"] = prior
        return out

    def perturb_inputs(self, batch: dict) -> dict:
        """The training batch with `augment.status_noise_*` on its ego status (the same batch when
        off); the rotated views of `loss` read the perturbed status too."""
        noise = self.config.augment.status_noise()
        if not any(noise.values()):
            return batch
        return {**batch, "ego_status": perturb_ego_status(batch["ego_status"], **noise)}

    def objectness_targets(self, bev_mask: torch.Tensor) -> torch.Tensor:
        """Y_obj [B, K] for `outputs["objectness"]` (M flattened [B, Hb*Wb] when angular=false)."""
        return self.sectors.labels(bev_mask)

    # ---- objective ---------------------------------------------------------------------------
    def loss(self, batch: dict, outputs: dict, step: int | None = None) -> tuple[torch.Tensor, dict]:
        """L = sum_k w_k L_k over the views (original + rotations in training, from training step
        `augment.start_step` on when `step` is given); terms are detached."""
        cfg, w = self.config, self.config.loss
        warming_up = step is not None and step < cfg.augment.start_step
        rotations = list(cfg.augment.rotations) if self.training and not warming_up else []
        if rotations and "bev" not in outputs:
            raise KeyError("outputs have no 'bev': call forward in training mode before loss with rotations")
        views = [(0.0, outputs, view_targets(batch, self.sectors, cfg.delta))]
        if rotations:
            views += self._rotated_views(batch, outputs, rotations)
        parts = {k: [] for k in TERMS}
        sample_weight = self._prior_residual_weight(outputs, views[0][2])
        braking = self._brake_labels(outputs, views[0][2])  # bool [B] | None; the same in every view
        if braking is not None:
            parts["brake"] = []
        for _, out, tgt in views:
            if w.spat:
                parts["spat"].append(losses.spatial_loss(out["objectness"], tgt["y_obj"]))
            if w.drm:
                parts["drm"].append(self._dreaming_loss(out))
            if w.imi:
                plan = out["traj"]
                if braking is not None:  # each mode imitates its own samples: the label picks the mode
                    plan = torch.where(braking[:, None, None], out["brake_traj"], plan)
                parts["imi"].append(
                    losses.imitation_loss(plan, tgt["gt_traj"], tgt["gt_traj_mask"], sample_weight)
                )
            if braking is not None:
                parts["brake"].append(brake_loss(out["brake_logit"], braking, cfg.planner.brake_pos_weight))
            if w.dir:
                parts["dir"].append(
                    losses.direction_loss(out["direction"], tgt["direction"], tgt["gt_traj_mask"])
                )
        if w.cons and len(views) > 1:
            original = outputs["traj"]
            if cfg.augment.consistency_grad == "rotated":
                original = original.detach()  # the original plan is the target; only the views move
            parts["cons"].append(losses.consistency_loss({r: o["traj"] for r, o, _ in views[1:]}, original))
        zero = outputs["traj"].new_zeros(())
        weights = self._view_weights(len(views))
        terms = {k: zero for k in TERMS}
        for k, v in parts.items():
            if k == "cons" and v:
                terms[k] = v[0]
            elif v:
                terms[k] = (torch.stack(v) * weights.to(v[0])).sum()
        total = sum(getattr(w, k) * terms[k] for k in TERMS)
        if braking is not None:  # the classifier's BCE (weight 1), and the share of braking samples
            total = total + terms["brake"]
            terms["brake_rate"] = braking.float().mean()
        if w.drm and cfg.decoder.free_nats:  # the unclipped KL, which the floor hides in train/drm
            terms["drm_kl"] = torch.stack([o["kl"].mean() for _, o, _ in views]).mean()
        if self.detection is not None:
            terms["det"] = self._detection_loss(batch, outputs)
            total = total + cfg.detection_head.weight * terms["det"]
        if self.contact is not None:  # label-free: the ROIs' bottom edges on flat ground
            terms["contact"] = self.contact.loss(outputs["contact_logit"], batch["rois"], batch["lidar2img"])
            total = total + cfg.ground_contact.weight * terms["contact"]
        return total, {k: v.detach() for k, v in terms.items()}

    def _prior_residual_weight(self, outputs: dict, targets: dict) -> torch.Tensor | None:
        """[B] imitation weights 1 + planner.prior_residual_weight x (metres the expert's future lies
        from the prior's plan), or None when off: the samples the prior cannot explain (a pedestrian
        stepping out, a leader braking) are the ones only the cameras can, and with L1 each sample
        pulls on the correction equally however far off the prior is."""
        alpha = self.config.planner.prior_residual_weight
        if not alpha or "prior_traj" not in outputs:
            return None
        residual = losses.prior_residual(outputs["prior_traj"], targets["gt_traj"], targets["gt_traj_mask"])
        return 1.0 + alpha * residual.detach()

    def _brake_labels(self, outputs: dict, targets: dict) -> torch.Tensor | None:
        """bool [B]: the samples where the expert brakes against the prior's plan (`planner.brake_mode`),
        or None when off."""
        if "brake_logit" not in outputs or "prior_traj" not in outputs:
            return None
        ratio = self.config.planner.brake_ratio
        return brake_labels(outputs["prior_traj"], targets["gt_traj"], targets["gt_traj_mask"], ratio)

    def _rotated_views(self, batch: dict, outputs: dict, rotations: list) -> list:
        """[(r, outputs, targets)] of every rotated view, all views through the head in one batch
        [R*B] (the same numbers as one call per view, at a fraction of the cost of small CPU calls)."""
        cfg, b = self.config, batch["command"].shape[0]
        targets = [view_targets(batch, self.sectors, cfg.delta, r, cfg.augment.command) for r in rotations]
        bev = torch.cat([rotate_features(outputs["bev"], r) for r in rotations])  # (R*B, C, Hb, Wb)
        ego = None
        if cfg.use_ego_status:
            ego = torch.cat([rotate_ego_status(batch["ego_status"], r) for r in rotations])  # (R*B, E)
        heading = torch.cat([outputs["traj"].new_full((b,), math.radians(r)) for r in rotations])
        prior = outputs.get("prior_traj")
        if prior is not None:
            prior = torch.cat([rotate_points(prior, math.radians(r)) for r in rotations])  # (R*B, T, 2)
        target = None
        if cfg.use_target_point:  # the route turns with the view, as the trajectory does
            target = torch.cat([rotate_points(batch["target_point"], math.radians(r)) for r in rotations])
        command = torch.cat([t["command"] for t in targets])
        out = self.head(bev, command, ego, heading, prior, target)
        return [
            (r, {k: v[i * b : (i + 1) * b] for k, v in out.items()}, targets[i])
            for i, r in enumerate(rotations)
        ]

    def _dreaming_loss(self, out: dict) -> torch.Tensor:
        d = self.config.decoder
        elements = self.sectors.num_tokens * self.config.channels  # K*C latent elements per step
        return losses.dreaming_loss(out["kl"], out.get("kl_sum"), d.free_nats, d.free_nats_scope, elements)

    def _detection_loss(self, batch: dict, outputs: dict) -> torch.Tensor:
        """L_det on the original view from `gt_boxes_3d`: the one loss that needs 3D manual labels."""
        if "gt_boxes_3d" not in batch:
            raise KeyError(
                "model.detection_head.enabled=true trains on 3D labels: the training batch has no "
                f"'gt_boxes_3d' (keys: {sorted(batch)})"
            )
        targets = self.detection.targets(batch["gt_boxes_3d"], outputs["det_heatmap"].device)
        box_weight = self.config.detection_head.box_weight
        return losses.detection_loss(outputs["det_heatmap"], outputs["det_box"], targets, box_weight)

    def _view_weights(self, views: int) -> torch.Tensor:
        """[views] weights of the original view and the rotated ones in each supervised term."""
        share = self.config.augment.original_weight
        if share is None or views == 1:
            return torch.full((views,), 1.0 / views)
        return torch.tensor([share] + [(1.0 - share) / (views - 1)] * (views - 1))


def _flatten(d: dict, prefix: str = "model") -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flatten(v, f"{prefix}.{k}"))
        else:
            out[f"{prefix}.{k}"] = v
    return out
