"""uad: end-to-end autonomous driving without 3D manual annotation (UAD, NeurIPS 2024)."""

__version__ = "0.1.0"
