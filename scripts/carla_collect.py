"""Record raw logs in CARLA with its autopilot driving the ego car (docs/carla.md, docs/raw_logs.md):

    python scripts/carla_collect.py out=/data/carla_logs [town=Town05 episodes=10 seconds=60 rig=stp3 port=2000]

A thin command line over `uad.carla.collect.run_collection` (config: conf/carla_collect.yaml); needs a
running CARLA 0.9.x server and the `carla` client of its version. `--cfg job` prints the config.
"""

from __future__ import annotations

import hydra
from omegaconf import DictConfig, OmegaConf

from uad import CONFIG_DIR
from uad.carla.collect_config import collect_config


@hydra.main(version_base="1.3", config_path=CONFIG_DIR, config_name="carla_collect")
def main(cfg: DictConfig) -> None:
    try:
        config = collect_config(OmegaConf.to_container(cfg, resolve=True))
    except ValueError as err:
        raise SystemExit(f"error: {err}") from None
    from uad.carla.collect import run_collection  # imports carla: after the config is known good

    try:
        logs = run_collection(config)
    except ConnectionError as err:
        raise SystemExit(f"error: {err}") from None
    except KeyboardInterrupt:
        print(f"interrupted: the logs written are listed above and in {config.out}/collect.jsonl")
        raise SystemExit(130) from None
    print(f"{len(logs)} log(s) in {config.out}")


if __name__ == "__main__":
    main()
