"""Shim: `python eval.py ckpt_path=... [overrides]` runs `uad.eval.main` (also installed as `uad-eval`)."""

from uad.eval import main

if __name__ == "__main__":
    main()
