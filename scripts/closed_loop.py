"""Closed-loop driving score of a checkpoint, the expert and the non-visual baselines in the town:

    python scripts/closed_loop.py ckpt_path=<run dir or ckpt> [agent=uad|expert|<baseline>|all] [routes=default|smoke]

A thin command line over `uad.closed_loop.app.run_closed_loop` (config: conf/closed_loop.yaml).
"""

from __future__ import annotations

import hydra
from omegaconf import DictConfig

from uad import CONFIG_DIR
from uad.closed_loop.app import run_closed_loop


@hydra.main(version_base="1.3", config_path=CONFIG_DIR, config_name="closed_loop")
def main(cfg: DictConfig) -> None:
    run_closed_loop(cfg)


if __name__ == "__main__":
    main()
