"""The ground-contact stop's threshold per checkpoint, by a rule fixed before any drive.

Why: the heads of different fits sit at different probabilities, so one fixed threshold stops one
checkpoint often and another never (docs/closed_loop.md, "a stop threshold per checkpoint"). The rule:
the highest threshold of `CALIBRATION_GRID` at which the stop cuts at least `share` of a split's plans
inside their first second (what sets the controller's speed). `scripts/ground_contact_check.py
--calibrate` prints it with its table; `uad.closed_loop.drive_settings` writes it into a run.
"""

from __future__ import annotations

from itertools import islice

import torch

from uad.model.ground_contact import stop_before_contact

CALIBRATION_GRID = tuple(round(0.05 * k, 2) for k in range(1, 20))
EARLY_WAYPOINTS = 2  # the plan's first second: waypoints at 0.5 and 1.0 s


def stop_cuts(model, out: dict, thresholds) -> dict:
    """{threshold: (cut anywhere [B], cut inside 1 s [B])} of one batch's plans `out["traj"]` by the
    stop of `model` (a UAD with its ground-contact head) at each threshold."""
    cfg = model.config.ground_contact
    heeded = model.contact.stop_map(out["contact_logit"])  # (B, H, W)
    cuts = {}
    for p in thresholds:
        stopped, _ = stop_before_contact(
            out["traj"], heeded, model.contact.grid, p, cfg.stop_half_width, cfg.stop_margin
        )
        changed = (stopped != out["traj"]).any(-1)  # (B, T)
        cuts[p] = (changed.any(1), changed[:, :EARLY_WAYPOINTS].any(1))
    return cuts


def early_cut_shares(model, loader, batches: int, thresholds=CALIBRATION_GRID) -> dict:
    """{threshold: share of the loader's first `batches` batches' plans the stop cuts inside 1 s}."""
    early = {p: [] for p in thresholds}
    with torch.no_grad():
        for batch in islice(loader, batches):
            for p, (_, inside) in stop_cuts(model, model(batch), thresholds).items():
                early[p].append(inside)
    return {p: float(torch.cat(e).float().mean()) for p, e in early.items()}


def calibrated_threshold(thresholds, early_shares, share: float) -> float | None:
    """The highest threshold whose share of plans cut inside 1 s is at least `share`; None if none is."""
    check_share(share, "share")
    passing = [p for p, e in zip(thresholds, early_shares) if e >= share]
    return max(passing) if passing else None


def check_share(share: float, name: str) -> None:
    if not 0 < share < 1:
        raise ValueError(f"stop calibration: {name}={share} must be a share in (0, 1)")
