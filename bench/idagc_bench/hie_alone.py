"""The policy's HIE trained alone on the intent windows, with the baselines' data, loop and epochs.

IDAGC trains its HIE jointly with behaviour cloning, for the policy's steps. This predictor separates
the architecture from that budget: the same Transformer CVAE (prior from the past, posterior from
future-past cross-attention) on the baselines' inputs, standardisation and epochs, predicting the
future as a residual over constant-velocity extrapolation whose position units grow with the
horizon, as the policy's intent frame does. Point prediction: the future decoded from the prior's
mean; samples: prior draws.
"""

from __future__ import annotations

import numpy as np
import torch

from .baselines._torch_base import TorchBaseline, to_relative
from .baselines.constant_velocity import ConstantVelocityBaseline
from lerobot_policy_idagc.intent import HumanIntentEncoder

RATE_HZ = 100.0
PATCH = 10  # samples per token, the policy's default intent_patch_size


def _residual_units(horizon: int) -> np.ndarray:
    """(horizon, 6): position residuals of step k in k / horizon (intent_frame.py), velocities in 1."""
    units = np.ones((horizon, 6), np.float32)
    units[:, :3] = (np.arange(1, horizon + 1, dtype=np.float32) / horizon)[:, None]
    return units


class HIEAlone(TorchBaseline):
    center_targets = False  # a zero residual (the zero-initialised output) is constant velocity

    def __init__(self, *args, dim: int = 128, heads: int = 4, latent_dim: int = 32, kl_free_bits: float = 2.0,
                 patch: int = PATCH, **kwargs):
        super().__init__(*args, **kwargs)
        self.dim, self.heads, self.latent_dim, self.kl_free_bits = dim, heads, latent_dim, kl_free_bits
        self.patch = patch

    def _build(self, n_channels, t_obs):
        return HumanIntentEncoder(n_channels, 6, t_obs, self.horizon, self.dim, self.heads, 2 * self.dim,
                                  past_layers=2, future_layers=2, decoder_layers=2, latent_dim=self.latent_dim,
                                  dropout=0.1, patch=self.patch)

    def _training_data(self, X, Y, mask):
        Xr, Yr, _ = to_relative(X, Y)
        return Xr, (Yr - self._reference(Xr)) / _residual_units(self.horizon), mask

    def _reference(self, Xr: np.ndarray) -> np.ndarray:
        """Constant-velocity extrapolation of a relative window (its newest position is 0)."""
        return ConstantVelocityBaseline(RATE_HZ, self.horizon).predict(Xr)

    def _loss(self, xn, yn, w):
        out = self.net(xn, yn, w)
        recon = (((out.future - yn) ** 2).mean(-1) * w).sum() / w.sum().clamp(min=1.0)
        return recon + out.posterior.kl_to(out.prior).clamp_min(self.kl_free_bits).mean()

    def _validation_loss(self, xn, yn, w):
        # The point prediction's error (the prior's mean decoded), not the ELBO: the ELBO's KL sits at its
        # free-bits floor and its reconstruction is of a prior sample, so it barely moves while the prediction
        # still improves, and early stopping on it ended the training within a few epochs.
        recon = ((self.net(xn, sample=False).future - yn) ** 2).mean(-1)
        return (recon * w).sum() / w.sum().clamp(min=1.0)

    def _absolute(self, residual: torch.Tensor, Xr: np.ndarray, p0: np.ndarray) -> np.ndarray:
        y = self.y_norm.inverse(residual.detach().numpy()) * _residual_units(self.horizon)
        y += self._reference(Xr)
        y[..., :3] += p0
        return y

    def _inputs(self, X):
        if self.net is None:
            raise RuntimeError("HIEAlone used before fit")
        Xr, p0 = to_relative(np.asarray(X, np.float32))
        return Xr, p0, torch.from_numpy(self.x_norm(Xr))

    def predict(self, X) -> np.ndarray:
        Xr, p0, xn = self._inputs(X)
        with torch.no_grad():
            return self._absolute(self.net(xn, sample=False).future, Xr, p0)

    def sample(self, X, k: int) -> np.ndarray:
        """(K, N, horizon, 6) futures from prior draws."""
        Xr, p0, xn = self._inputs(X)
        futures = self.net.sample_futures(xn, k)  # (N, K, horizon, 6)
        return np.stack([self._absolute(futures[:, i], Xr, p0) for i in range(k)])
