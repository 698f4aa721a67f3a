"""Benchmarks: the paper's runtime table, cost vs theta and size, training and data throughput.

    python scripts/benchmark.py mode=latency model=uad_tiny iterations=3
    python scripts/benchmark.py mode=scaling model=uad_tiny sizes=[] iterations=2
    python scripts/benchmark.py mode=train experiment=synthetic iterations=24
    python scripts/benchmark.py mode=data workers=[0,2]

Config: conf/benchmark.yaml; the runner is `uad.benchmarks.runner.run`. See docs/benchmarks.md.
"""

from __future__ import annotations

import hydra
from omegaconf import DictConfig

from uad import CONFIG_DIR
from uad.benchmarks.runner import run


@hydra.main(version_base="1.3", config_path=CONFIG_DIR, config_name="benchmark")
def main(cfg: DictConfig) -> None:
    run(cfg)


if __name__ == "__main__":
    main()
