"""On-policy aggregation (DAgger) with the town's expert as teacher:

    python scripts/aggregate.py [recipe=driving] [aggregation.rounds=2] [init_ckpt=<run dir>]

A thin command line over `uad.closed_loop.app.run_aggregation_config` (config: conf/aggregate.yaml).
"""

from __future__ import annotations

import hydra
from omegaconf import DictConfig

from uad import CONFIG_DIR
from uad.closed_loop.app import run_aggregation_config


@hydra.main(version_base="1.3", config_path=CONFIG_DIR, config_name="aggregate")
def main(cfg: DictConfig) -> None:
    run_aggregation_config(cfg)


if __name__ == "__main__":
    main()
