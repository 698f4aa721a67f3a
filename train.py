"""Shim: `python train.py [overrides]` runs `uad.train.main` (also installed as `uad-train`)."""

from uad.train import main

if __name__ == "__main__":
    main()
