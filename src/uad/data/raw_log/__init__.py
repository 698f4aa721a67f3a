"""Unlabeled camera logs as training data (docs/raw_logs.md): frames, calibration, ego poses, optional
CAN/IMU; no labels. `reader` checks the files, `keyframes` matches frames to 2 Hz keyframes and
interpolates poses, `dataset` builds the batch, `writer` writes a log (for the exporters of `export`)."""

from uad.data.raw_log.dataset import RawLogDataset
from uad.data.raw_log.errors import RawLogError, RawLogMissingError

__all__ = ["RawLogDataset", "RawLogError", "RawLogMissingError"]
