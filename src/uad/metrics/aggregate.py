"""The three open-loop protocols: which samples and steps count, and how steps become "@T s".

* `uniad` (NoAvg, UniAD `PlanningMetric.compute`): value@T = the step-2T value summed over *all*
  samples / number of samples; masked steps count 0; a collision counts only where the GT box does not.
* `temavg` (ST-P3 / VAD `compute_planner_metric_stp3`): per sample, value@T = mean over steps 1..2T of
  the L2 and of the collision indicator (GT-colliding steps count 0 but stay in the mean), averaged
  over samples whose whole future is valid (`fut_valid_flag`).
* `bevplanner` (BEV-Planner `get_bboxes` metric_dict): L2 as `temavg`; collision / intersection@T =
  max over steps 1..2T of the indicator ("any by T", GT-colliding steps excluded), over future-valid samples.

Everything reduces to per-sample numerators summed over samples, divided at the end by a per-horizon
divisor (steps averaged) and the sample count: sums of sums, so accumulating in any split (batches,
DDP ranks) gives the same numbers. Rates are returned in percent, L2 in metres.
"""

from __future__ import annotations

import torch

PROTOCOLS = ("uniad", "temavg", "bevplanner")
PROTOCOL_KEYS = {"uniad": "noavg", "temavg": "temavg", "bevplanner": "bevplanner"}
HORIZONS = (1, 2, 3)  # seconds
STEPS_PER_SECOND = 2  # nuScenes keyframes at 0.5 s
QUANTITIES = ("l2", "col", "col_point", "int")  # metres, then percent


def check_protocol(protocol: str) -> None:
    if protocol not in PROTOCOLS:
        raise ValueError(f"unknown planning protocol {protocol!r}; choose one of {PROTOCOLS}")


def horizon_steps(num_steps: int) -> list[int]:
    """Number of steps up to each horizon (2, 4, 6); raises if the trajectory is shorter than 3 s."""
    steps = [h * STEPS_PER_SECOND for h in HORIZONS]
    if num_steps < steps[-1]:
        raise ValueError(f"planning metrics need >= {steps[-1]} future steps (3 s at 0.5 s), got {num_steps}")
    return steps


def divisors(protocol: str, quantity: str) -> torch.Tensor:
    """Per-horizon divisor [3] applied to the summed numerators: the number of averaged steps, or 1."""
    check_protocol(protocol)
    averaged = protocol == "temavg" or (protocol == "bevplanner" and quantity == "l2")
    steps = [h * STEPS_PER_SECOND if averaged else 1 for h in HORIZONS]
    return torch.tensor(steps, dtype=torch.float64)


def sample_terms(l2, collisions, mask, protocol, intersections=None) -> tuple[dict, dict, torch.Tensor]:
    """Per-sample numerators {quantity: [B, 3]}, divisors {quantity: [3]} and sample weights [B].

    l2 [B, T] from `l2_per_step`; collisions dict(point, box, gt_box) [B, T]; mask [B, T];
    intersections dict(box, gt_box) [B, T] or None.
    """
    check_protocol(protocol)
    valid = mask > 0
    steps = horizon_steps(valid.shape[1])
    per_step = {
        "l2": l2.double() * valid,
        "col": (collisions["box"] & ~collisions["gt_box"] & valid).double(),
        "col_point": (collisions["point"] & ~collisions["gt_box"] & valid).double(),
    }
    if intersections is not None:
        per_step["int"] = (intersections["box"] & ~intersections["gt_box"] & valid).double()
    idx = torch.tensor([s - 1 for s in steps], device=valid.device)
    nums, divs = {}, {}
    for name, x in per_step.items():
        if protocol == "uniad":
            nums[name] = x[:, idx]
        elif protocol == "bevplanner" and name != "l2":
            nums[name] = x.cummax(dim=1).values[:, idx]
        else:  # step mean: sum here, divide by the number of steps at the end (exact under any split)
            nums[name] = x.cumsum(dim=1)[:, idx]
        divs[name] = divisors(protocol, name).to(valid.device)
    if protocol == "uniad":
        weight = torch.ones(valid.shape[0], dtype=torch.float64, device=valid.device)
    else:
        weight = valid.all(dim=1).double()
    return nums, divs, weight


def finalize(sums: torch.Tensor, divisor: torch.Tensor, count: torch.Tensor, quantity: str) -> dict:
    """{"{q}_1s", "{q}_2s", "{q}_3s", "{q}_avg"} from summed numerators [3]; NaN when count is 0."""
    values = sums / divisor / count
    if quantity != "l2":
        values = values * 100.0  # percent, as the papers print collision / intersection rates
    out = {f"{quantity}_{h}s": float(v) for h, v in zip(HORIZONS, values)}
    out[f"{quantity}_avg"] = float(values.mean())
    return out


def not_available(quantity: str) -> dict:
    """The keys of `finalize` with null values: the samples lack the ground truth the quantity needs
    (a raw log has no occupancy or road boundary), which must never read as a perfect 0."""
    return {**{f"{quantity}_{h}s": None for h in HORIZONS}, f"{quantity}_avg": None}


def aggregate(l2, collisions, mask, protocol: str, intersections=None) -> dict:
    """Protocol values at 1 s / 2 s / 3 s and their average (see module doc), plus the sample count `n`.

    Keys: l2_1s..l2_avg (m), col_* (box collision, %), col_point_* (%), int_* (%, when given), n.
    """
    nums, divs, weight = sample_terms(l2, collisions, mask, protocol, intersections)
    count = weight.sum()
    out = {}
    for name in nums:
        out.update(finalize((nums[name] * weight[:, None]).sum(0), divs[name], count, name))
    out["n"] = float(count)
    return out
