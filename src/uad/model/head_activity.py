"""How much the plan head does: the size of its correction to a plan prior and its live hidden units.

Why: behind a plan prior the head's last layer starts at zero, and a ReLU regression MLP can then lose
its hidden units one by one until the correction is a constant; the model drives exactly as its prior
and no camera input reaches the plan. Open-loop L2 alone does not show it (the prior is good), so
`scripts/plan_head_units.py` prints these numbers per checkpoint. With `planner.brake_mode` it also
says how often the braking mode is taken, and on how many of the samples the label calls braking.
"""

from __future__ import annotations

import torch

from uad.data.batch import model_inputs
from uad.model.brake_mode import brake_labels


@torch.no_grad()
def head_activity(model, batches) -> dict:
    """model: a UAD in eval mode; batches: an iterable of collated samples ->
    {samples, hidden_live (share of the regression MLP's hidden units positive on at least one
    sample and step), correction_m (mean L2 between the plan and the prior's plan over samples and
    steps; None without a prior), correction_std_m (its spread over samples: 0 = a constant),
    brake_taken (share of samples whose plan is the braking mode's), brake_recall (that share among the
    samples the training label calls braking); both None without `planner.brake_mode`}."""
    hidden = model.planner.regression[1]  # the hidden activation: (B, T, C) per batch
    seen: list[torch.Tensor] = []
    hook = hidden.register_forward_hook(lambda module, inputs, output: seen.append(output > 0))
    corrections, taken, labelled = [], [], []
    ratio = model.config.planner.brake_ratio
    try:
        for batch in batches:
            out = model(batch)
            if model.plan_prior is not None:
                prior = model.plan_prior(model_inputs(batch))  # (B, T, 2)
                corrections.append((out["traj"] - prior).norm(dim=-1).mean(1))  # (B,)
            if "brake_logit" in out:  # (brake_mode needs a prior, so `prior` is this batch's)
                taken.append(out["brake_logit"] > 0)
                labelled.append(brake_labels(prior, batch["gt_traj"], batch["gt_traj_mask"], ratio))
    finally:
        hook.remove()
    if not seen:
        raise ValueError("head_activity: no batches")
    live = torch.cat([s.flatten(0, -2) for s in seen]).any(0)  # (C,)
    per_sample = torch.cat(corrections) if corrections else None
    brake = {"brake_taken": None, "brake_recall": None}
    if taken:
        taken, labelled = torch.cat(taken), torch.cat(labelled)
        brake["brake_taken"] = float(taken.float().mean())
        brake["brake_recall"] = float(taken[labelled].float().mean()) if labelled.any() else None
    return {
        "samples": sum(int(s.shape[0]) for s in seen),
        "hidden_live": float(live.float().mean()),
        "correction_m": None if per_sample is None else float(per_sample.mean()),
        "correction_std_m": None if per_sample is None else float(per_sample.std(unbiased=False)),
        **brake,
    }
