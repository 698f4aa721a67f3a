"""uad: end-to-end autonomous driving without 3D manual annotation (UAD, NeurIPS 2024)."""

__version__ = "0.1.0"

from pathlib import Path as _Path

# the Hydra config tree (conf/ at the repository root; the package is installed in editable mode)
CONFIG_DIR = str(_Path(__file__).resolve().parents[2] / "conf")
