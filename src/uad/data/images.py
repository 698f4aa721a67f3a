"""Camera files -> network images, and calibrations -> projections of the resized images.

Images are decoded with PIL (JPEG draft mode lets the decoder downscale by 2/4/8 for free) and resized
to `image_size` = (H, W). The intrinsics are scaled from the recorded size (corner-aligned:
u' = u * W / W0), so `lidar2img` is a pure function of the calibration and needs no decoding. Shared
by the nuScenes and raw-log sources, so the same file gives the same pixels through either.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from PIL import Image


def decode_rgb(path: Path, image_size: tuple[int, int]) -> torch.Tensor:
    """float [3, H, W] in [0, 1]; PIL's OSError / ValueError / SyntaxError pass through for the caller."""
    height, width = image_size
    with Image.open(path) as image:
        image.draft("RGB", (width, height))
        rgb = image.convert("RGB").resize((width, height), Image.BILINEAR)
    array = np.asarray(rgb, dtype=np.uint8)  # (H, W, 3)
    return torch.from_numpy(array.copy()).permute(2, 0, 1).float() / 255.0


def lidar2img(
    intrinsic: np.ndarray, cam_from_lidar: np.ndarray, recorded_size: np.ndarray, image_size: tuple[int, int]
) -> np.ndarray:
    """[N, 4, 4] projections from the planning frame to pixels of the resized images.

    intrinsic [N, 3, 3], cam_from_lidar [N, 4, 4], recorded_size [N, 2] = (W0, H0) of the files.
    """
    height, width = image_size
    count = intrinsic.shape[0]
    k4 = np.tile(np.eye(4), (count, 1, 1))  # (N, 4, 4)
    k4[:, :3, :3] = intrinsic
    scale = np.tile(np.eye(4), (count, 1, 1))
    scale[:, 0, 0] = width / recorded_size[:, 0]
    scale[:, 1, 1] = height / recorded_size[:, 1]
    return scale @ k4 @ cam_from_lidar
