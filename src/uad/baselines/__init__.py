"""Non-visual baselines: planners that read no camera, one per set of non-camera inputs.

Every evaluation table sets each model row beside the baseline that reads the same non-camera inputs
(DESIGN.md §8), because a model's win must come from its cameras, not from ego state:

| name | title | reads | learned |
|---|---|---|---|
| `mean_trajectory` | Mean trajectory | command | per-command mean of the train split |
| `constant_velocity` | Constant velocity | ego_motion | nothing |
| `ego_motion_mlp` | Ego-motion MLP | ego_motion, command | MLP (the strict model's inputs) |
| `ego_state_mlp` | Ego-state MLP | ego_motion, ego_status, command | MLP (AD-MLP-like; the CAN-bus / ego-status model's inputs) |
| `target_point_mlp` | Target-point MLP | ego_motion, ego_status, command, target_point | MLP (a target-point model's inputs; only where the source has the key) |

API (also what closed-loop agents use): `BASELINES[name]` is the class; `fit_baselines(inputs,
names, seed)` fits them on a data source's `planning_inputs()` (whole-split tensors, no pixels);
`baseline.predict(batch) -> [B, T, 2]` reads only `baseline.reads` of a collated batch (no GT key
needed); `same_input_baseline(model_config.non_camera_inputs())` names a model's comparison row.
"""

from __future__ import annotations

from collections.abc import Iterable

from uad.baselines.base import Baseline
from uad.baselines.constant_velocity import ConstantVelocityBaseline
from uad.baselines.ego_motion_mlp import EgoMotionMLPBaseline
from uad.baselines.ego_state_mlp import EgoStateMLPBaseline
from uad.baselines.mean_trajectory import MeanTrajectoryBaseline
from uad.baselines.target_point_mlp import TargetPointMLPBaseline
from uad.data.batch import OPTIONAL_INPUT_KEYS

BASELINES: dict[str, type[Baseline]] = {
    cls.name: cls
    for cls in (
        MeanTrajectoryBaseline,
        ConstantVelocityBaseline,
        EgoMotionMLPBaseline,
        EgoStateMLPBaseline,
        TargetPointMLPBaseline,
    )
}


def every_baseline(inputs=()) -> tuple[str, ...]:
    """The baselines a source can feed: those that read no optional input key (`target_point`) it lacks."""
    return tuple(n for n, c in BASELINES.items() if set(c.reads) & set(OPTIONAL_INPUT_KEYS) <= set(inputs))


def baseline_names(value, inputs=()) -> tuple[str, ...]:
    """The config's `baseline` option as names: a list of names, `true` (every baseline the optional
    input keys `inputs` can feed) or `false`/null (none)."""
    if value is None or value is False:
        return ()
    if value is True:
        return every_baseline(inputs)
    names = (value,) if isinstance(value, str) else tuple(value)
    unknown = [n for n in names if n not in BASELINES]
    if unknown:
        raise ValueError(f"unknown baseline(s) {unknown}: choose from {list(BASELINES)} (or [] for none)")
    if len(set(names)) != len(names):
        raise ValueError(f"baseline lists a name twice: {list(names)}")
    return names


def fit_baselines(inputs: dict, names: Iterable[str] | None = None, seed: int = 0) -> dict[str, Baseline]:
    """{name: fitted baseline} in the given order (default: every one the inputs can feed), on
    whole-split planning inputs (see `Baseline`)."""
    if names is None:
        names = every_baseline(inputs)
    num_steps = inputs["gt_traj"].shape[1]
    return {
        name: BASELINES[name](num_steps=num_steps).fit(inputs, seed=seed)
        for name in baseline_names(list(names))
    }


def same_input_baseline(reads: Iterable[str]) -> str:
    """Name of the learned baseline that reads exactly these non-camera keys (order does not matter):
    (ego_motion, command) -> ego_motion_mlp; (ego_motion, command, ego_status) -> ego_state_mlp."""
    keys = set(reads)
    for name, cls in BASELINES.items():
        if cls.learned and set(cls.reads) == keys:
            return name
    known = {n: list(c.reads) for n, c in BASELINES.items() if c.learned}
    raise ValueError(f"no learned baseline reads exactly {sorted(keys)}; the learned ones read {known}")


__all__ = [
    "BASELINES",
    "Baseline",
    "ConstantVelocityBaseline",
    "EgoMotionMLPBaseline",
    "EgoStateMLPBaseline",
    "MeanTrajectoryBaseline",
    "TargetPointMLPBaseline",
    "baseline_names",
    "every_baseline",
    "fit_baselines",
    "same_input_baseline",
]
