"""Typed model configuration: one dataclass per component, validated on construction.

The YAML files in conf/model/ are plain nodes with exactly these fields; `UADConfig.from_dict`
builds the tree and rejects unknown keys, so a typo in an override fails loudly. The image size is
owned by the data config; `image_size` here only records the input the model expects and is checked
in `forward` (null accepts any size).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from uad.classes import GROUPS
from uad.geometry import num_sectors, rotation_quarter_turns

PRETRAINED_CHOICES = ("none", "imagenet", "coco", "nuimages")
FREE_NATS_SCOPES = ("step", "sum")


@dataclass
class BackboneConfig:
    name: str = "resnet50"  # any timm model name that supports features_only
    pretrained: str = (
        "none"  # none | imagenet | coco | nuimages: selects <weights_dir>/<name>_<pretrained>.pth
    )
    checkpoint: str | None = None  # explicit local weight file; wins over `pretrained`
    weights_dir: str = "weights"  # where `pretrained` looks for files
    out_indices: list[int] = field(
        default_factory=lambda: [2, 3, 4]
    )  # timm feature levels (strides 8, 16, 32)
    frozen_stages: int = 1  # stem + this many stages get no gradient (-1: train everything)
    norm_eval: bool = True  # keep BatchNorm in eval mode while training (BEVFormer)
    # images whose frozen-trunk features are kept in memory (0 = off); needs every stage frozen
    # (frozen_stages >= the trunk's last stage, 4 for the EfficientNets) and norm_eval (uad.model.trunk_cache)
    trunk_cache: int = 0

    def __post_init__(self):
        import timm

        if not timm.is_model(self.name):
            close = timm.list_models(f"*{self.name.split('_')[0]}*")[:8]
            raise ValueError(f"model.backbone.name={self.name!r} is not a timm model (similar: {close})")
        if self.pretrained not in PRETRAINED_CHOICES:
            raise ValueError(
                f"model.backbone.pretrained={self.pretrained!r} must be one of {PRETRAINED_CHOICES}"
            )
        if not self.out_indices or any(i < 0 for i in self.out_indices):
            raise ValueError(f"model.backbone.out_indices={self.out_indices} must be non-empty, >= 0")
        if self.frozen_stages < -1:
            raise ValueError(f"model.backbone.frozen_stages={self.frozen_stages} must be >= -1")
        if self.trunk_cache and not self.norm_eval:
            raise ValueError(
                f"model.backbone.trunk_cache={self.trunk_cache} caches a fixed trunk: it needs "
                "norm_eval=true (BatchNorm statistics frozen) and every stage frozen"
            )


@dataclass
class EncoderConfig:
    layers: int = 3  # BEVFormer encoder layers
    heads: int = 8  # attention heads of both deformable attentions
    points: int = 2  # sampling points per head, level and pillar height (spatial cross-attention)
    temporal_points: int = 4  # sampling points per head and frame (temporal self-attention)
    pillar_heights: list[float] = field(default_factory=lambda: [-4.5, -2.17, 0.17, 2.5])  # metres, z up
    ffn_dim: int = 512  # hidden width of the feed-forward block
    chunk: int = 8192  # queries per grid_sample chunk (bounds memory at 200x200)
    can_bus: bool = False  # add BEVFormer's CAN-bus embedding (ego motion + ego_status) to the BEV queries

    def __post_init__(self):
        for key in ("layers", "heads", "points", "temporal_points", "ffn_dim", "chunk"):
            if getattr(self, key) <= 0:
                raise ValueError(f"model.encoder.{key}={getattr(self, key)} must be > 0")
        if not self.pillar_heights:
            raise ValueError("model.encoder.pillar_heights must list at least one height")


@dataclass
class PerceptionConfig:
    heads: int = 8  # heads of the angular-query cross-attention
    ffn_dim: int = 512


@dataclass
class DecoderConfig:
    window: int = 1  # neighbouring sectors each side a feature point attends to; -1 = all K
    circular_update: bool = True  # False: the sector features stay F_a in every layer
    heads: int = 8
    min_std: float = 0.1  # floor of the Gaussian heads' sigma (keeps the KL finite)
    # Remedies for a posterior collapsing onto the prior (L_drm -> 0); the defaults are the paper's plain
    # KL(posterior || prior). kl_balance = alpha of DreamerV2's KL balancing:
    # alpha * KL(sg(post) || prior) + (1 - alpha) * KL(post || sg(prior)) (DreamerV2: 0.8); null = off
    kl_balance: float | None = None
    # free nats: the KL (nats, summed over sectors and channels) counts no less than this floor, so a KL
    # under it gets no gradient (DreamerV3: 1 nat); 0 = off. free_nats_scope: "step" clips each step's
    # KL, "sum" the KL summed over the T steps. L_drm stays in today's units (mean per element)
    free_nats: float = 0.0
    free_nats_scope: str = "step"

    def __post_init__(self):
        if self.window < -1:
            raise ValueError(f"model.decoder.window={self.window} must be >= -1 (-1 = all sectors)")
        if self.min_std <= 0:
            raise ValueError(f"model.decoder.min_std={self.min_std} must be > 0")
        if self.kl_balance is not None and not 0 <= self.kl_balance <= 1:
            raise ValueError(f"model.decoder.kl_balance={self.kl_balance} must be in [0, 1] or null")
        if not self.free_nats >= 0:
            raise ValueError(f"model.decoder.free_nats={self.free_nats} must be >= 0 (0 = off)")
        if self.free_nats_scope not in FREE_NATS_SCOPES:
            raise ValueError(
                f"model.decoder.free_nats_scope={self.free_nats_scope!r} must be one of {FREE_NATS_SCOPES}"
            )


@dataclass
class PlannerConfig:
    heads: int = 8  # heads of the ego-query cross-attention
    # non-visual plan prior (`uad.model.plan_prior`): null, or ego_state_mlp / target_point_mlp = the plan
    # is that frozen baseline's plan (fitted on the train split at the start of fit) + the head's correction
    prior: str | None = None
    # imitation weight of a sample = 1 + this x its prior residual (metres of mean L2 between the expert's
    # future and the prior's plan); 0 = every sample alike (the paper's L_imi). Needs a prior.
    prior_residual_weight: float = 0.0
    # hidden activation of the planner's MLPs: relu (UniAD's PlanHead) or leaky_relu, whose units keep a
    # gradient below zero and so cannot die (a ReLU head behind a zero-init last layer can: docs/closed_loop.md)
    activation: str = "relu"
    # the head also reads F_b at the prior plan's waypoints (bilinear, per step t): what lies where the
    # prior would take the car, so an object on that path can change the plan. Needs a prior; off = the paper
    path_read: bool = False
    # a second plan mode for braking, picked by a classifier of "the expert brakes" (uad.model.brake_mode):
    # the label is the expert's future ending short of brake_ratio x the prior plan's reach; braking
    # samples weigh brake_pos_weight in its BCE. Needs a prior; off = the paper
    brake_mode: bool = False
    brake_ratio: float = 0.7
    brake_pos_weight: float = 1.0

    def __post_init__(self):
        from uad.model.plan_prior import PRIORS
        from uad.model.planner import ACTIVATIONS

        if self.activation not in ACTIVATIONS:
            raise ValueError(
                f"model.planner.activation={self.activation!r} must be one of {tuple(ACTIVATIONS)}"
            )

        if self.prior is not None and self.prior not in PRIORS:
            raise ValueError(f"model.planner.prior={self.prior!r} must be null or one of {PRIORS}")
        if not self.prior_residual_weight >= 0:
            raise ValueError(
                f"model.planner.prior_residual_weight={self.prior_residual_weight} must be >= 0 (0 = off)"
            )
        if self.prior_residual_weight and self.prior is None:
            raise ValueError(
                f"model.planner.prior_residual_weight={self.prior_residual_weight} weighs samples by their "
                "residual from the plan prior: it needs model.planner.prior"
            )
        if self.brake_mode and self.prior is None:
            raise ValueError(
                "model.planner.brake_mode=true labels braking against the plan prior's reach: it needs "
                "model.planner.prior"
            )
        if not 0 < self.brake_ratio <= 1:
            raise ValueError(f"model.planner.brake_ratio={self.brake_ratio} must be in (0, 1]")
        if not self.brake_pos_weight > 0:
            raise ValueError(f"model.planner.brake_pos_weight={self.brake_pos_weight} must be > 0")
        if self.path_read and self.prior is None:
            raise ValueError(
                "model.planner.path_read=true reads F_b along the plan prior's waypoints: it needs "
                "model.planner.prior"
            )


@dataclass
class LossConfig:
    spat: float = 2.0  # angular objectness BCE
    drm: float = 0.1  # dreaming KL
    imi: float = 1.0  # imitation L1
    dir: float = 2.0  # direction CE
    cons: float = 1.0  # directional consistency L1

    def __post_init__(self):
        for key, value in dataclasses.asdict(self).items():
            if not value >= 0:
                raise ValueError(f"model.loss.{key}={value} must be >= 0 (0 disables the term)")


@dataclass
class DetectionHeadConfig:
    """The paper's Tab. 8 row: a CenterPoint-style 3D detection head on F_b. Off by default; when on,
    training reads `gt_boxes_3d` (3D manual labels, evaluation-only otherwise: DESIGN.md §3)."""

    enabled: bool = False
    weight: float = 1.0  # weight of L_det in L
    box_weight: float = 0.25  # weight of the box L1 inside L_det (CenterPoint's regression weight)
    min_radius: int = 1  # floor of each box's Gaussian radius on the heatmap, in BEV cells
    min_overlap: float = 0.1  # CenterNet's Gaussian radius: IoU the box keeps at a corner shifted by r

    def __post_init__(self):
        if not self.weight >= 0 or not self.box_weight >= 0:
            raise ValueError(
                f"model.detection_head.weight={self.weight} and box_weight={self.box_weight} must be >= 0"
            )
        if self.min_radius < 0 or not 0 < self.min_overlap < 1:
            raise ValueError(
                f"model.detection_head.min_radius={self.min_radius} must be >= 0 and "
                f"min_overlap={self.min_overlap} in (0, 1)"
            )


@dataclass
class GroundContactConfig:
    """A label-free head on F_b for where objects stand on the ground (`uad.model.ground_contact`),
    and the stop that reads it while driving. Off by default (not built)."""

    enabled: bool = False
    weight: float = 1.0  # weight of L_contact in L
    pos_weight: float = 10.0  # BCE weight of a contact cell (they are rare)
    ground_z: float | None = None  # m: the ground in the planning frame (minus the rig's LiDAR height)
    upsample: int = 4  # the contact map is this many times finer than F_b (a 2 m BEV cell holds a lane)
    # the stop, in evaluation and driving only (training imitates the plan as it is); null = no stop
    stop_threshold: float | None = None  # contact probability that ends the plan
    stop_half_width: float = 1.0  # m either side of the plan's path that count (the car's half width)
    stop_groups: list[str] = field(default_factory=lambda: ["vehicle", "pedestrian"])  # the groups it heeds
    stop_margin: float = 3.0  # m before the first contact the plan ends

    def __post_init__(self):
        if self.enabled and self.ground_z is None:
            raise ValueError(
                "model.ground_contact.enabled=true needs model.ground_contact.ground_z (metres, minus the "
                "rig's LiDAR height: -2.5 for rig=stp3)"
            )
        if not self.weight >= 0 or not self.pos_weight > 0:
            raise ValueError(
                f"model.ground_contact.weight={self.weight} must be >= 0 and pos_weight={self.pos_weight} > 0"
            )
        if self.stop_threshold is not None and not 0 < self.stop_threshold < 1:
            raise ValueError(
                f"model.ground_contact.stop_threshold={self.stop_threshold} must be in (0, 1) or null"
            )
        if self.upsample < 1:
            raise ValueError(f"model.ground_contact.upsample={self.upsample} must be >= 1")
        unknown = [g for g in self.stop_groups if g not in GROUPS]
        if unknown or not self.stop_groups:
            raise ValueError(
                f"model.ground_contact.stop_groups={self.stop_groups}: choose from {list(GROUPS)}"
            )
        if not self.stop_half_width >= 0 or not self.stop_margin >= 0:
            raise ValueError(
                f"model.ground_contact.stop_half_width={self.stop_half_width} and "
                f"stop_margin={self.stop_margin} must be >= 0 metres"
            )


VIEW_COMMANDS = ("rederive", "keep")
CONSISTENCY_GRADS = ("both", "rotated")  # what L_cons moves (AugmentConfig.consistency_grad)


@dataclass
class AugmentConfig:
    rotations: list[float] = field(default_factory=lambda: [90.0, 180.0, 270.0])  # degrees; [] = off
    # command of a rotated view: "rederive" = UniAD rule on the rotated GT trajectory; "keep" = the
    # original command (it is relative to the ego's heading, which the rotation turns with the world)
    command: str = "rederive"
    # planner is told the ego's heading in the view (r for view r, 0 at inference): a learned embedding
    # of (cos r, sin r) added to the ego queries; False: it must infer the view from the BEV features
    heading_token: bool = False
    start_step: int = 0  # training step from which the rotated views are added (a warm-up without them)
    # share of the original view in each supervised term; the rotated views split the rest equally.
    # null: a plain mean over all views (the original gets 1 / (1 + len(rotations)))
    original_weight: float | None = None
    # what L_cons moves: "both" (the paper's term as written: the original and the rotated plans are
    # pulled together) or "rotated" (the original view's plan is a fixed target, as a teacher: only the
    # rotated views learn to agree with it, and the original plan answers to L_imi alone)
    consistency_grad: str = "both"
    # training-time noise on the ego status the model reads (uad.model.ego_status_noise; 0 = off):
    # relative std of the velocity and speed, std of the acceleration (m/s^2) and the yaw rate (rad/s)
    status_noise_speed: float = 0.0
    status_noise_accel: float = 0.0
    status_noise_yaw_rate: float = 0.0

    def status_noise(self) -> dict[str, float]:
        return {
            "speed": self.status_noise_speed,
            "accel": self.status_noise_accel,
            "yaw_rate": self.status_noise_yaw_rate,
        }

    def __post_init__(self):
        for key, value in self.status_noise().items():
            if not value >= 0:
                raise ValueError(f"model.augment.status_noise_{key}={value} must be >= 0")
        if self.consistency_grad not in CONSISTENCY_GRADS:
            raise ValueError(
                f"model.augment.consistency_grad={self.consistency_grad!r} must be one of {CONSISTENCY_GRADS}"
            )
        if self.command not in VIEW_COMMANDS:
            raise ValueError(f"model.augment.command={self.command!r} must be one of {VIEW_COMMANDS}")
        if self.start_step < 0:
            raise ValueError(f"model.augment.start_step={self.start_step} must be >= 0")
        if self.original_weight is not None and not 0 < self.original_weight <= 1:
            raise ValueError(
                f"model.augment.original_weight={self.original_weight} must be in (0, 1] or null"
            )
        turns = []
        for r in self.rotations:
            try:
                k = rotation_quarter_turns(r)
            except ValueError as err:
                raise ValueError(f"model.augment.rotations: {err}") from None
            if k == 0:
                raise ValueError(f"model.augment.rotations: {r} is the identity view (already view 0)")
            turns.append(k)
        if len(set(turns)) != len(turns):
            raise ValueError(f"model.augment.rotations={self.rotations} repeats a view")


@dataclass
class UADConfig:
    bev_size: int = 50  # BEV cells per side (the grid is square)
    half_range: float = 51.2  # metres from the ego to the BEV edge
    channels: int = 64  # C, width of every feature
    num_steps: int = 6  # T future steps = dreaming-decoder layers = ego queries
    angular: bool = True  # False: BEV cells play the sectors' role (no-angular ablation)
    theta: float = 4.0  # partition angle in degrees, must divide 360
    delta: float = 1.2  # direction-label threshold in metres
    use_ego_status: bool = False  # feed ego_status to the plan head (the paper's diamond rows)
    # feed the route's target point to the plan head (a non-camera input as TransFuser / TCP read it;
    # not the paper's method: its own rows, set beside the baselines that read it too)
    use_target_point: bool = False
    image_size: list[int] | None = None  # expected [H, W] of the input images; null = any
    compile: bool = False  # torch.compile the backbone and BEV encoder in place
    channels_last: bool = False  # channels_last memory format for the backbone
    backbone: BackboneConfig = field(default_factory=BackboneConfig)
    encoder: EncoderConfig = field(default_factory=EncoderConfig)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    decoder: DecoderConfig = field(default_factory=DecoderConfig)
    planner: PlannerConfig = field(default_factory=PlannerConfig)
    loss: LossConfig = field(default_factory=LossConfig)
    augment: AugmentConfig = field(default_factory=AugmentConfig)
    detection_head: DetectionHeadConfig = field(default_factory=DetectionHeadConfig)
    ground_contact: GroundContactConfig = field(default_factory=GroundContactConfig)

    def __post_init__(self):
        if isinstance(self.bev_size, (list, tuple)):
            if len(self.bev_size) != 2 or self.bev_size[0] != self.bev_size[1]:
                raise ValueError(f"model.bev_size={list(self.bev_size)}: the BEV grid must be square")
            self.bev_size = int(self.bev_size[0])
        if int(self.bev_size) != self.bev_size or self.bev_size <= 0:
            raise ValueError(f"model.bev_size={self.bev_size} must be a positive integer")
        if not self.half_range > 0:
            raise ValueError(f"model.half_range={self.half_range} must be > 0 metres")
        try:
            num_sectors(self.theta)
        except ValueError as err:
            raise ValueError(f"model.theta: {err}") from None
        if self.num_steps <= 0 or self.delta <= 0:
            raise ValueError(f"model.num_steps={self.num_steps} and model.delta={self.delta} must be > 0")
        if self.image_size is not None:
            if len(self.image_size) != 2 or any(int(s) != s or s <= 0 for s in self.image_size):
                raise ValueError(f"model.image_size={self.image_size} must be [H, W] positive integers")
        for key, heads in (
            ("encoder", self.encoder.heads),
            ("perception", self.perception.heads),
            ("decoder", self.decoder.heads),
            ("planner", self.planner.heads),
        ):
            if self.channels % heads:
                raise ValueError(
                    f"model.channels={self.channels} must be divisible by model.{key}.heads={heads}"
                )
        if self.channels % 4:
            raise ValueError(f"model.channels={self.channels} must be divisible by 4 (position encodings)")
        noisy = [f"status_noise_{k}" for k, v in self.augment.status_noise().items() if v > 0]
        if noisy and "ego_status" not in self.non_camera_inputs():
            raise ValueError(
                f"model.augment.{noisy[0]} perturbs ego_status, which this model does not read "
                "(model.use_ego_status=false and model.encoder.can_bus=false)"
            )
        if self.planner.prior is not None and not self.use_ego_status:
            raise ValueError(
                f"model.planner.prior={self.planner.prior!r} reads ego status: it needs model.use_ego_status=true"
            )
        if self.planner.prior == "target_point_mlp" and not self.use_target_point:
            raise ValueError(
                "model.planner.prior='target_point_mlp' reads the route's target point: it needs "
                "model.use_target_point=true"
            )

    def non_camera_inputs(self) -> tuple[str, ...]:
        """The batch keys besides images and lidar2img that the model reads: `ego_motion` (temporal
        alignment) and `command` always, `ego_status` through the CAN-bus path or the planner."""
        keys = ["ego_motion", "command"]
        if self.encoder.can_bus or self.use_ego_status:
            keys.append("ego_status")
        if self.use_target_point:
            keys.append("target_point")
        return tuple(keys)

    def input_setting(self) -> str:
        """Name of the non-camera input setting (README "Non-camera inputs"): `strict` (alignment only),
        `paper` (CAN bus on the BEV queries: the paper's default rows, as UniAD), `ego` (the planner
        reads ego status: the paper's diamond rows, CAN bus on as well), `ego-no-can-bus` (the rest);
        `+target-point` after it when the planner reads the route's target point."""
        if self.use_ego_status:
            setting = "ego" if self.encoder.can_bus else "ego-no-can-bus"
        else:
            setting = "paper" if self.encoder.can_bus else "strict"
        return setting + ("+target-point" if self.use_target_point else "")

    @classmethod
    def from_dict(cls, d: dict) -> UADConfig:
        return _build(cls, dict(d), "model")

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def _build(cls, d: dict, where: str):
    """Nested dataclass from a plain dict; unknown keys are an error naming the key."""
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(d) - set(fields))
    if unknown:
        raise ValueError(f"{where}: unknown config keys {unknown} (known: {sorted(fields)})")
    kwargs = {}
    for name, value in d.items():
        sub = _SUBCONFIGS.get(name) if cls is UADConfig else None
        if sub is not None and isinstance(value, dict):
            value = _build(sub, value, f"{where}.{name}")
        elif isinstance(value, tuple):
            value = list(value)
        kwargs[name] = value
    return cls(**kwargs)


_SUBCONFIGS = {
    "backbone": BackboneConfig,
    "encoder": EncoderConfig,
    "perception": PerceptionConfig,
    "decoder": DecoderConfig,
    "planner": PlannerConfig,
    "loss": LossConfig,
    "augment": AugmentConfig,
    "detection_head": DetectionHeadConfig,
    "ground_contact": GroundContactConfig,
}
