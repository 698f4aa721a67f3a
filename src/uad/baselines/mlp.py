"""The learned non-visual baselines' shared part: a small MLP from non-camera features to a plan.

In the manner of AD-MLP (Zhai et al. 2023, "Rethinking the open-loop evaluation of end-to-end
autonomous driving in nuScenes"): features -> 2 hidden layers of 256 with ReLU -> T x 2 per-step
deltas, summed over time into waypoints (the same parametrisation as the UAD plan head, so a step's
error does not have to be relearned at every later step). Inputs are standardised with the train
split's mean and std (stored in the state; a feature constant on the train split is only centred).
Training: masked L1 to gt_traj, AdamW lr 1e-3, 3,000 steps of 256 samples drawn with replacement by
a seeded generator. Initialisation and sampling use their own seeded RNG (the global torch RNG is
forked, so fitting a baseline does not change what a model run draws), on the CPU in one thread:
the result is a function of (inputs, seed), and the tiny matrices would only lose to thread
contention. A few seconds per baseline on a 2-core machine.
"""

from __future__ import annotations

from contextlib import contextmanager

import torch
from torch import nn

from uad.baselines.base import FIT_KEYS, Baseline


@contextmanager
def one_thread():
    """Run torch single-threaded, restoring the caller's thread count afterwards."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(threads)


def masked_l1(pred: torch.Tensor, gt: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Mean |pred - gt| over the valid steps: pred, gt [B, T, 2], mask [B, T]."""
    valid = (mask > 0).to(pred.dtype)[..., None]  # (B, T, 1)
    return ((pred - gt).abs() * valid).sum() / (2 * valid.sum()).clamp(min=1)


class MLPBaseline(Baseline):
    """Subclasses define `features(data) -> [B, F]` from their `reads` keys."""

    learned = True
    description = "MLP fitted on the train split"
    hidden, steps, batch_size, lr = 256, 3000, 256, 1e-3

    def __init__(self, num_steps: int = 6):
        super().__init__(num_steps)
        self.net: nn.Sequential | None = None
        self.mean = self.std = None
        self.train_loss: float | None = None  # masked L1 (m) of the last training step

    def features(self, data: dict) -> torch.Tensor:
        raise NotImplementedError

    def build_net(self, num_features: int) -> nn.Sequential:
        h = self.hidden
        return nn.Sequential(
            nn.Linear(num_features, h),
            nn.ReLU(),
            nn.Linear(h, h),
            nn.ReLU(),
            nn.Linear(h, 2 * self.num_steps),
        )

    def plan_of(self, net: nn.Module, z: torch.Tensor) -> torch.Tensor:
        return net(z).view(z.shape[0], self.num_steps, 2).cumsum(1)  # (B, T, 2) waypoints

    def fit(self, inputs: dict, seed: int = 0) -> MLPBaseline:
        data = self.inputs_of(inputs, FIT_KEYS)
        self.check_steps(data["gt_traj"])
        x = self.features(data).detach().float().cpu()  # (S, F)
        gt, mask = data["gt_traj"].float().cpu(), data["gt_traj_mask"].float().cpu()
        mean = x.mean(0)
        std = x.std(0) if len(x) > 1 else torch.ones(x.shape[1])
        std = torch.where(std > 1e-6, std, torch.ones_like(std))
        z = (x - mean) / std
        with one_thread(), torch.random.fork_rng(devices=[]), torch.enable_grad():
            torch.manual_seed(seed)
            net = self.build_net(x.shape[1])
            generator = torch.Generator().manual_seed(seed)
            optimizer = torch.optim.AdamW(net.parameters(), lr=self.lr)
            for _ in range(self.steps):
                idx = torch.randint(len(z), (self.batch_size,), generator=generator)
                loss = masked_l1(self.plan_of(net, z[idx]), gt[idx], mask[idx])
                optimizer.zero_grad(set_to_none=True)
                loss.backward()
                optimizer.step()
        self.net, self.mean, self.std, self.train_loss = net.eval(), mean, std, float(loss.detach())
        return self

    @torch.no_grad()
    def predict(self, batch: dict) -> torch.Tensor:
        if self.net is None:
            raise RuntimeError(f"baseline {self.name!r} is not fitted: call fit(inputs) or load_state_dict")
        x = self.features(self.inputs_of(batch)).float()  # (B, F)
        net = self.net.to(x.device)
        return self.plan_of(net, (x - self.mean.to(x.device)) / self.std.to(x.device))  # (B, T, 2)

    def state_dict(self) -> dict:
        if self.net is None:
            raise RuntimeError(f"baseline {self.name!r} is not fitted: nothing to save")
        net = {k: v.detach().cpu().clone() for k, v in self.net.state_dict().items()}
        return {"net": net, "mean": self.mean.clone(), "std": self.std.clone()}

    def load_state_dict(self, state: dict) -> None:
        for key in ("net", "mean", "std"):
            if key not in state:
                raise KeyError(f"baseline {self.name!r}: state has no {key!r} (keys: {sorted(state)})")
        net = self.build_net(state["mean"].shape[0])
        net.load_state_dict(state["net"])
        self.net, self.mean, self.std = net.eval(), state["mean"].float(), state["std"].float()
