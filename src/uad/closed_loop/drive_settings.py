"""A run's own drive settings: what `scripts/closed_loop.py ckpt_path=<run>` drives its checkpoint with.

Why: some settings of a recipe are chosen after its fit and act only closed loop: the ground-contact
stop's threshold, calibrated per checkpoint (`uad.closed_loop.stop_calibration`), and the stop's
release (`uad.closed_loop.stop_release`). Passed on each command line, a plain drive of the run would
not be the recipe that was selected. The train config's `drive` node names them; after the fit and its
evaluation (which read the model config alone), `write_drive_settings` writes `<run>/drive.yaml`:

    stop_threshold: 0.3            # absent: the checkpoint's own model.ground_contact.stop_threshold
    stop_release: {hold_ticks: 20, creep_ticks: 4}
    checkpoint: last.ckpt          # the checkpoint the threshold was calibrated on
    calibration: {share: 0.05, batches: 80, split: val, early_cut_shares: {'0.05': 0.31, ...}}

A drive of that checkpoint reads the file (`closed_loop.yaml`'s `drive_settings: true`); a setting on
the command line (`+uad_model.ground_contact.stop_threshold=...`, `uad_stop_release=...`) wins.
`scripts/drive_settings.py <run>` writes the file for a run trained before it existed.
"""

from __future__ import annotations

from pathlib import Path

from omegaconf import OmegaConf

from uad.checkpoint import run_dir_of

DRIVE_FILE = "drive.yaml"
DRIVE_KEYS = ("stop_calibration", "calibration_batches", "stop_release")  # the train config's `drive` node
SETTINGS_KEYS = ("stop_threshold", "stop_release", "checkpoint", "calibration")  # drive.yaml


def drive_config(node) -> dict:
    """The train config's `drive` node as a dict (None or {} -> {}), checked before any fit runs: its
    keys, the calibration share and the release's fields."""
    from uad.closed_loop.stop_calibration import check_share
    from uad.closed_loop.stop_release import StopRelease

    drive = OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else dict(node or {})
    unknown = sorted(set(drive) - set(DRIVE_KEYS))
    if unknown:
        raise ValueError(f"drive: unknown key(s) {unknown}; known: {list(DRIVE_KEYS)}")
    if drive.get("stop_calibration") is not None:
        check_share(float(drive["stop_calibration"]), "drive.stop_calibration")
    if drive.get("stop_release"):
        StopRelease(**drive["stop_release"])
    return drive


def wanted(drive: dict) -> bool:
    """Whether the `drive` node asks for any setting (else no drive.yaml is written)."""
    return drive.get("stop_calibration") is not None or bool(drive.get("stop_release"))


def write_drive_settings(run_dir, drive: dict, ckpt_path: str, loader, log=print, model=None) -> dict:
    """Calibrate (if `drive.stop_calibration`; `drive` as `drive_config` returns it) the stop of
    `ckpt_path` (`model`: that checkpoint already loaded as a drive loads it) on `loader` (the val split)
    and write `<run_dir>/drive.yaml`; returns its content ({} and no file when `drive` sets nothing)."""
    from uad.closed_loop.agents.uad import UADAgent
    from uad.closed_loop.stop_calibration import CALIBRATION_GRID, calibrated_threshold, early_cut_shares

    settings = {}
    if drive.get("stop_release"):
        settings["stop_release"] = dict(drive["stop_release"])
    share = drive.get("stop_calibration")
    if share is not None:
        model = model if model is not None else UADAgent(ckpt_path).model
        if model.contact is None:
            raise ValueError(
                f"drive.stop_calibration={share}: checkpoint {ckpt_path} has no ground-contact head "
                "(model.ground_contact.enabled=false); set drive.stop_calibration=null"
            )
        batches = int(drive.get("calibration_batches", 80))
        shares = early_cut_shares(model, loader, batches)
        chosen = calibrated_threshold(CALIBRATION_GRID, list(shares.values()), float(share))
        settings["checkpoint"] = Path(ckpt_path).name
        settings["calibration"] = {"share": float(share), "batches": batches, "split": "val"}
        settings["calibration"]["early_cut_shares"] = {f"{p:.2f}": round(e, 4) for p, e in shares.items()}
        if chosen is None:
            log(
                f"drive.stop_calibration: no threshold of {CALIBRATION_GRID[0]}..{CALIBRATION_GRID[-1]} "
                f"cuts {share:.0%} of the val plans inside 1 s; drives keep the model's stop_threshold "
                f"{model.config.ground_contact.stop_threshold}"
            )
        else:
            settings["stop_threshold"] = chosen
    if settings:
        OmegaConf.save(OmegaConf.create(settings), Path(run_dir) / DRIVE_FILE)
        log(f"drive settings: {Path(run_dir) / DRIVE_FILE}: {describe(settings)}")
    return settings


def read_drive_settings(ckpt_file: str) -> dict:
    """The drive.yaml of the run holding checkpoint file `ckpt_file`, {} without one. A threshold
    calibrated on another checkpoint of the run is left out: it was not chosen for this one."""
    path = run_dir_of(ckpt_file) / DRIVE_FILE
    if not path.is_file():
        return {}
    settings = OmegaConf.to_container(OmegaConf.load(path), resolve=True)
    unknown = sorted(set(settings) - set(SETTINGS_KEYS))
    if unknown:
        raise ValueError(f"{path}: unknown key(s) {unknown}")
    calibrated_on = settings.get("checkpoint")
    if calibrated_on and Path(ckpt_file).name != calibrated_on:
        settings.pop("stop_threshold", None)
    return settings


def apply_drive_settings(settings: dict, uad_model: dict, release: dict | None) -> tuple[dict, dict | None]:
    """(uad_model, stop_release) of a drive: the command line's, and the run's settings where it sets none."""
    uad_model = {k: dict(v) if isinstance(v, dict) else v for k, v in (uad_model or {}).items()}
    if "stop_threshold" in settings:
        contact = uad_model.setdefault("ground_contact", {})
        contact.setdefault("stop_threshold", settings["stop_threshold"])
    if release is None and settings.get("stop_release"):
        release = dict(settings["stop_release"])
    return uad_model, release


def describe(settings: dict) -> str:
    parts = []
    if "stop_threshold" in settings:
        parts.append(f"stop threshold {settings['stop_threshold']} (calibrated on {settings['checkpoint']})")
    if settings.get("stop_release"):
        r = settings["stop_release"]
        parts.append(f"stop release after {r['hold_ticks']} ticks held, {r['creep_ticks']} of creep")
    return "; ".join(parts) or "none"
