"""Write a run's drive.yaml (`uad.closed_loop.drive_settings`) after the fact:

    python scripts/drive_settings.py <run dir>                      # the run's own `drive` config node
    python scripts/drive_settings.py <run dir> --stop-calibration 0.05 --batches 80 --release 20 4

What `train.py` writes after the fit when its config's `drive` node asks for it; this is for a run
trained before that node existed, or to set it anew. The options replace the run's node; the stop is
calibrated on the run's last checkpoint over its val split, as a drive of `ckpt_path=<run dir>` uses it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from omegaconf import OmegaConf


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("run", type=Path, help="a train.py run directory")
    parser.add_argument("--stop-calibration", type=float, metavar="SHARE", help="drive.stop_calibration")
    parser.add_argument("--batches", type=int, help="drive.calibration_batches (default 80)")
    parser.add_argument("--release", type=int, nargs=2, metavar=("HOLD", "CREEP"), help="drive.stop_release")
    args = parser.parse_args(argv)

    from uad.checkpoint import resolve_ckpt_path
    from uad.closed_loop.agents.uad import run_model_and_data
    from uad.closed_loop.drive_settings import drive_config, wanted, write_drive_settings

    config = args.run / "config_resolved.yaml"
    if not config.is_file():
        raise SystemExit(f"drive_settings: {config} does not exist (not a train.py run directory?)")
    drive = drive_config(OmegaConf.load(config).get("drive"))
    if args.stop_calibration is not None:
        drive["stop_calibration"] = args.stop_calibration
    if args.batches is not None:
        drive["calibration_batches"] = args.batches
    if args.release is not None:
        drive["stop_release"] = {"hold_ticks": args.release[0], "creep_ticks": args.release[1]}
    drive = drive_config(drive)
    if not wanted(drive):
        raise SystemExit(
            f"drive_settings: {config} has no drive settings; give --stop-calibration and/or --release"
        )
    model, datamodule = run_model_and_data(args.run, "validate")  # its last.ckpt, as a drive loads it
    ckpt = resolve_ckpt_path(str(args.run), "logs", "train", "**")
    write_drive_settings(args.run, drive, ckpt, datamodule.val_dataloader(), model=model)


if __name__ == "__main__":
    main()
