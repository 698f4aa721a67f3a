"""Camera images and projections for the resized images.

Images are decoded with PIL (JPEG draft mode lets the decoder downscale by 2/4/8 for free), resized
to `image_size` = (H, W) and normalised with `batch.normalize_images`. The intrinsics are scaled from
the size recorded in `sample_data` (corner-aligned: u' = u * W / W0), so `lidar2img` is a pure function
of the index and needs no decoding.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from PIL import Image

from uad.data.batch import normalize_images
from uad.data.nuscenes.errors import SYNTHETIC_HINT, NuScenesDataError, check_image


def load_images(paths: list[Path], image_size: tuple[int, int]) -> torch.Tensor:
    """Normalised float [N, 3, H, W] of the camera files `paths`."""
    height, width = image_size
    out = torch.empty(len(paths), 3, height, width)
    for n, path in enumerate(paths):
        check_image(path)
        try:
            with Image.open(path) as image:
                image.draft("RGB", (width, height))
                rgb = image.convert("RGB").resize((width, height), Image.BILINEAR)
        except (OSError, ValueError, SyntaxError) as err:
            raise NuScenesDataError(
                f"nuScenes: camera image {path} failed to decode ({err}); re-extract it from the samples "
                f"archive; {SYNTHETIC_HINT}"
            ) from err
        array = np.asarray(rgb, dtype=np.uint8)  # (H, W, 3)
        out[n] = torch.from_numpy(array.copy()).permute(2, 0, 1).float() / 255.0  # (3, H, W)
    return normalize_images(out)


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
