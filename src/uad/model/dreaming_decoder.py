"""Angular-wise dreaming decoder: a world model over sectors, one layer per future step.

Layer t:  s = CrossAttention(Q^{t-1}, F^t) per sector (padding masked);  Q^t = GRU(s, Q^{t-1});
circular update F^{t+1} = F^t + CrossAttention(F^t, Q^t), where each feature point attends to the
queries of its own and `window` neighbouring sectors (gathered: cost K*N*(2w+1), linear in the
number of cells); prior head on Q^{t-1}, posterior head on Q^t -> diagonal Gaussians, and the
dreaming loss is KL(posterior || prior) averaged over steps, sectors and channels.

`decoder.kl_balance` (DreamerV2) splits the KL's gradient between the two heads without changing its
value: alpha * KL(sg(post) || prior) trains the prior towards the posterior, (1 - alpha) *
KL(post || sg(prior)) the posterior towards the prior. Free nats act on the per-step KL summed over
sectors and channels (`kl_sum` [B, T], returned beside `kl`), in `uad.model.losses.dreaming_loss`.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn

from uad.model.attention import MaskedCrossAttention
from uad.model.config import DecoderConfig


def gaussian_kl(mu_p, std_p, mu_q, std_q) -> torch.Tensor:
    """KL(N(mu_p, std_p) || N(mu_q, std_q)) per element, diagonal Gaussians."""
    return torch.log(std_q / std_p) + (std_p**2 + (mu_p - mu_q) ** 2) / (2 * std_q**2) - 0.5


class GaussianHead(nn.Module):
    def __init__(self, channels: int, min_std: float):
        super().__init__()
        self.proj, self.min_std = nn.Linear(channels, 2 * channels), min_std

    def forward(self, q: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        mu, raw = self.proj(q).chunk(2, -1)
        return mu, F.softplus(raw) + self.min_std


def balanced_kl(post, prior, alpha: float | None) -> torch.Tensor:
    """KL(post || prior) per element from ((mu, std), (mu, std)); with alpha, DreamerV2's balancing."""
    if alpha is None:
        return gaussian_kl(*post, *prior)
    sg = [t.detach() for t in (*post, *prior)]
    return alpha * gaussian_kl(*sg[:2], *prior) + (1 - alpha) * gaussian_kl(*post, *sg[2:])


class DreamingLayer(nn.Module):
    def __init__(self, cfg: DecoderConfig, channels: int, dream: bool, last: bool = False):
        super().__init__()
        self.kl_balance = cfg.kl_balance
        self.observe = MaskedCrossAttention(channels, cfg.heads)
        self.gru = nn.GRUCell(channels, channels)
        # the last layer's F^{T+1} would feed no one: no update there (and no unused DDP parameters)
        self.update = MaskedCrossAttention(channels, cfg.heads) if cfg.circular_update and not last else None
        self.prior = GaussianHead(channels, cfg.min_std) if dream else None
        self.posterior = GaussianHead(channels, cfg.min_std) if dream else None

    def forward(self, q_prev, feats, valid, neighbours):
        """Q^{t-1} [B, K, C], F^t [B, K, N, C], valid [K, N] -> Q^t, F^{t+1}, KL [B, K, C] | None."""
        s = self.observe(q_prev[:, :, None], feats, valid[:, None, :])[:, :, 0]  # (B, K, C)
        q = self.gru(s.flatten(0, 1), q_prev.flatten(0, 1)).view_as(q_prev)  # (B, K, C)
        if self.update is not None:
            if neighbours is None:  # every point attends to all K queries
                upd = self.update(feats.flatten(1, 2), q).view_as(feats)  # (B, K, N, C)
            else:
                index, nvalid = neighbours
                keys = q[:, index]  # (B, K, M, C): own + neighbouring sectors' queries
                upd = self.update(feats, keys, nvalid[:, None, :])  # (B, K, N, C)
            feats = feats + upd * valid[None, :, :, None]  # padding stays exactly zero
        kl = None
        if self.prior is not None:
            mu_q, std_q = self.prior(q_prev)
            mu_p, std_p = self.posterior(q)
            kl = balanced_kl((mu_p, std_p), (mu_q, std_q), self.kl_balance)  # (B, K, C)
        return q, feats, kl


class DreamingDecoder(nn.Module):
    def __init__(self, cfg: DecoderConfig, channels: int, steps: int, dream: bool):
        super().__init__()
        self.layers = nn.ModuleList(
            DreamingLayer(cfg, channels, dream, last=t == steps - 1) for t in range(steps)
        )

    def forward(self, q0, feats, valid, neighbours, return_features: bool = False) -> dict:
        """Q_a [B, K, C], F_a [B, K, N, C] -> queries [B, T, K, C], kl [B] (mean per element) and
        kl_sum [B, T] (nats per step) | None, (features T x F^t)."""
        q, queries, kls, seen = q0, [], [], []
        for layer in self.layers:
            if return_features:
                seen.append(feats)
            q, feats, kl = layer(q, feats, valid, neighbours)
            queries.append(q)
            if kl is not None:
                kls.append(kl)
        out = {"queries": torch.stack(queries, 1), "kl": None, "kl_sum": None}
        if kls:
            out["kl"] = torch.stack([kl.mean((1, 2)) for kl in kls], 1).mean(1)  # (B,)
            out["kl_sum"] = torch.stack([kl.sum((1, 2)) for kl in kls], 1)  # (B, T)
        if return_features:
            out["features"] = seen
        return out
