"""Child-process command for Lightning DDP under Hydra, in single runs and in multiruns alike.

Lightning re-launches `sys.argv` for ranks > 0 with `hydra.run.dir` set to the *run-mode* directory.
Inside a multirun that is wrong twice: argv still holds `-m` and the whole sweep (each rank would
start its own sweep), and the run-mode directory is not the job's. Here the child gets exactly the
job's overrides (and config search path) and the job's output directory, so all ranks of a sweep job share one run dir.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence


def hydra_child_command(local_rank: int) -> tuple[Sequence[str], str]:
    from hydra.core.hydra_config import HydraConfig
    from hydra.utils import get_original_cwd, to_absolute_path

    import __main__

    hydra_cfg = HydraConfig.get()
    if __main__.__spec__ is None:
        command = [sys.executable, to_absolute_path(sys.argv[0])]
    else:
        command = [sys.executable, "-m", __main__.__spec__.name]
    command += list(hydra_cfg.overrides.task)
    # the config search path decides which configs exist at all: the ranks must compose the same tree
    command += [o for o in hydra_cfg.overrides.hydra if o.startswith("hydra.searchpath=")]
    command += [
        f"hydra.run.dir={hydra_cfg.runtime.output_dir}",
        f"hydra.job.name={hydra_cfg.job.name}_rank{local_rank}",
        "hydra.output_subdir=null",
    ]
    return command, get_original_cwd()


def install() -> None:
    """Route Lightning's subprocess launcher through `hydra_child_command`."""
    from lightning.pytorch.strategies.launchers import subprocess_script

    subprocess_script._hydra_subprocess_cmd = hydra_child_command


# what Lightning's launcher writes into os.environ for the ranks of one job
DDP_ENV_KEYS = ("LOCAL_RANK", "NODE_RANK", "WORLD_SIZE", "MASTER_ADDR", "MASTER_PORT", "PL_GLOBAL_SEED")


def ddp_env_snapshot() -> dict:
    import os

    return {key: os.environ.get(key) for key in DDP_ENV_KEYS}


def end_job(snapshot: dict) -> None:
    """After one sweep job: close its process group and restore the DDP environment, so that the
    next job of a multirun launches its own ranks instead of joining the previous job's."""
    import os

    import torch.distributed as dist

    if dist.is_available() and dist.is_initialized():
        dist.destroy_process_group()
    for key, value in snapshot.items():
        if value is None:
            os.environ.pop(key, None)
        else:
            os.environ[key] = value
