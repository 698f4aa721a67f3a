"""The batch contract (DESIGN.md §3): keys, shapes, dtypes, and which keys the model may read.

A *sample* is what a dataset's __getitem__ returns (no batch dimension); `collate` stacks tensors
and keeps per-sample structures (ROIs, GT boxes, meta) as lists. Keys are split by who may read them,
so that "the model never sees evaluation-only ground truth" holds by construction: the model is
handed `model_inputs(batch)`, and a test runs it on a batch without any other key.
"""

from __future__ import annotations

import torch

# what the network may read at inference time
MODEL_INPUT_KEYS = ("images", "lidar2img", "ego_motion", "ego_status", "command", "target_point")
# inputs only some sources give: the route's target point [2] (planning frame, m), where a source knows
# the route ahead (the town with `data.dataset.target_point`, its closed loop); read only by a model
# with `model.use_target_point=true` and by the baselines that name it
OPTIONAL_INPUT_KEYS = ("target_point",)
# training targets derived without 3D manual annotation (trajectory from ego poses, mask from 2D ROIs)
TARGET_KEYS = ("gt_traj", "gt_traj_mask", "bev_mask", "rois")
# ground truth that a real deployment would not have: evaluation and visualisation only. One exception,
# by choice: Tab. 8's row with `model.detection_head.enabled=true` trains its 3D detection head on
# `gt_boxes_3d` (3D manual labels), so its training batches must carry that key; forward never reads it
EVAL_ONLY_KEYS = ("occupancy", "drivable_boundary", "gt_boxes_3d", "gt_boxes_2d")
LIST_KEYS = ("rois", "gt_boxes_3d", "gt_boxes_2d", "meta")

# ego_status layout, planning frame: vx, vy (m/s), ax, ay (m/s^2), yaw rate (rad/s), speed (m/s)
EGO_STATUS_FIELDS = ("vx", "vy", "ax", "ay", "yaw_rate", "speed")
# the nuScenes six-camera order (its devkit channels): the default rig. The number of cameras of a batch
# is the data source's rig (DESIGN.md §12), read from its shape and `meta["camera_names"]`, never this
CAMERA_NAMES = (
    "CAM_FRONT",
    "CAM_FRONT_RIGHT",
    "CAM_FRONT_LEFT",
    "CAM_BACK",
    "CAM_BACK_LEFT",
    "CAM_BACK_RIGHT",
)
# images are RGB in [0, 1], then normalised with the ImageNet statistics the timm backbones expect
IMAGE_MEAN = (0.485, 0.456, 0.406)
IMAGE_STD = (0.229, 0.224, 0.225)
NUM_FUTURE_STEPS = 6
OCCUPANCY_SIZE = 200
BOUNDARY_SIZE = 1000

# per-sample layout: key -> (dtype, shape with symbolic dims). Q = queue length, N = cameras.
SAMPLE_SPEC = {
    "images": (torch.float32, ("Q", "N", 3, "H", "W")),
    "lidar2img": (torch.float32, ("Q", "N", 4, 4)),
    "ego_motion": (torch.float32, ("Q", 4, 4)),
    "ego_status": (torch.float32, (len(EGO_STATUS_FIELDS),)),
    "command": (torch.long, ()),
    "target_point": (torch.float32, (2,)),
    "gt_traj": (torch.float32, (NUM_FUTURE_STEPS, 2)),
    "gt_traj_mask": (torch.float32, (NUM_FUTURE_STEPS,)),
    "bev_mask": (torch.uint8, ("Hb", "Wb")),
    "occupancy": (torch.bool, (NUM_FUTURE_STEPS, OCCUPANCY_SIZE, OCCUPANCY_SIZE)),
    "drivable_boundary": (torch.bool, (BOUNDARY_SIZE, BOUNDARY_SIZE)),
}
# per-sample dicts of tensors: key -> {field: (dtype, trailing shape)}
ROI_SPEC = {
    "boxes": (torch.float32, (4,)),
    "cam": (torch.long, ()),
    "score": (torch.float32, ()),
    "label": (torch.long, ()),
}
GT_BOXES_3D_SPEC = {"boxes": (torch.float32, (7,)), "label": (torch.long, ()), "instance": (torch.long, ())}
GT_BOXES_2D_SPEC = {
    "boxes": (torch.float32, (4,)),
    "cam": (torch.long, ()),
    "label": (torch.long, ()),
    "visible": (torch.float32, ()),
    "instance": (torch.long, ()),
}


def normalize_images(rgb: torch.Tensor) -> torch.Tensor:
    """RGB in [0, 1], [..., 3, H, W] -> normalised network input."""
    mean = torch.tensor(IMAGE_MEAN, dtype=rgb.dtype, device=rgb.device)[:, None, None]
    std = torch.tensor(IMAGE_STD, dtype=rgb.dtype, device=rgb.device)[:, None, None]
    return (rgb - mean) / std


def denormalize_images(images: torch.Tensor) -> torch.Tensor:
    """Inverse of `normalize_images` (for detectors and visualisation), clamped to [0, 1]."""
    mean = torch.tensor(IMAGE_MEAN, dtype=images.dtype, device=images.device)[:, None, None]
    std = torch.tensor(IMAGE_STD, dtype=images.dtype, device=images.device)[:, None, None]
    return (images * std + mean).clamp(0, 1)


def collate(samples: list[dict]) -> dict:
    """Stack tensor keys along a new batch dimension; keep list keys as per-sample lists."""
    batch = {}
    for key in samples[0]:
        values = [s[key] for s in samples]
        batch[key] = values if key in LIST_KEYS else torch.stack(values)
    return batch


def model_inputs(batch: dict) -> dict:
    """The only keys the network's forward may read."""
    return {k: batch[k] for k in MODEL_INPUT_KEYS if k in batch}


def validate_sample(sample: dict, source: str = "sample") -> None:
    """Check a sample against the contract; raise naming the key, the expected and the actual layout."""
    missing = [k for k in (*SAMPLE_SPEC, *LIST_KEYS) if k not in sample and k not in OPTIONAL_INPUT_KEYS]
    if missing:
        raise KeyError(f"{source}: missing batch keys {missing}")
    dims: dict[str, int] = {}
    for key, (dtype, shape) in SAMPLE_SPEC.items():
        if key not in sample:
            continue
        value = sample[key]
        if value.dtype != dtype:
            raise TypeError(f"{source}: key {key!r} has dtype {value.dtype}, expected {dtype}")
        if len(value.shape) != len(shape):
            raise ValueError(f"{source}: key {key!r} has shape {tuple(value.shape)}, expected {shape}")
        for size, want in zip(value.shape, shape):
            if isinstance(want, str):
                want = dims.setdefault(want, size)
            if size != want:
                raise ValueError(
                    f"{source}: key {key!r} has shape {tuple(value.shape)}, expected {shape} {dims}"
                )
    names = sample["meta"].get("camera_names") if isinstance(sample["meta"], dict) else None
    if dims["N"] < 1 or (names is not None and len(names) != dims["N"]):
        raise ValueError(
            f"{source}: key 'images' holds {dims['N']} cameras but meta['camera_names'] names "
            f"{None if names is None else len(names)}: {names}"
        )
    if not torch.isfinite(sample["lidar2img"]).all():
        raise ValueError(f"{source}: key 'lidar2img' holds non-finite values")
    for key, spec in (
        ("rois", ROI_SPEC),
        ("gt_boxes_3d", GT_BOXES_3D_SPEC),
        ("gt_boxes_2d", GT_BOXES_2D_SPEC),
    ):
        _validate_fields(sample[key], spec, f"{source}: {key}")


def _validate_fields(fields: dict, spec: dict, where: str) -> None:
    count = None
    for name, (dtype, trailing) in spec.items():
        if name not in fields:
            raise KeyError(f"{where}: missing field {name!r}")
        value = fields[name]
        if value.dtype != dtype or tuple(value.shape[1:]) != trailing:
            raise ValueError(
                f"{where}.{name}: got {value.dtype} {tuple(value.shape)}, expected {dtype} [M, *{trailing}]"
            )
        count = value.shape[0] if count is None else count
        if value.shape[0] != count:
            raise ValueError(f"{where}.{name}: {value.shape[0]} rows, other fields have {count}")
