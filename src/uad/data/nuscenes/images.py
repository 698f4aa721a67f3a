"""nuScenes camera images: decoded and resized by `uad.data.images`, with nuScenes' own error message."""

from __future__ import annotations

from pathlib import Path

import torch

from uad.data.batch import normalize_images
from uad.data.images import decode_rgb
from uad.data.nuscenes.errors import SYNTHETIC_HINT, NuScenesDataError, check_image


def load_images(paths: list[Path], image_size: tuple[int, int]) -> torch.Tensor:
    """Normalised float [N, 3, H, W] of the camera files `paths`."""
    out = torch.empty(len(paths), 3, *image_size)
    for n, path in enumerate(paths):
        check_image(path)
        try:
            out[n] = decode_rgb(path, image_size)
        except (OSError, ValueError, SyntaxError) as err:
            raise NuScenesDataError(
                f"nuScenes: camera image {path} failed to decode ({err}); re-extract it from the samples "
                f"archive; {SYNTHETIC_HINT}"
            ) from err
    return normalize_images(out)
