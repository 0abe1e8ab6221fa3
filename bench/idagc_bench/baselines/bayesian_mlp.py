"""MLP with Monte-Carlo dropout over the flattened window (Ma et al. 2024 style Bayesian MLP).

Dropout stays on at prediction time: `sample` draws K futures, `predict` is their mean.
"""

import numpy as np
import torch
from torch import nn

from ._torch_base import TorchBaseline, to_relative


class BayesianMLPBaseline(TorchBaseline):
    def __init__(self, *args, dropout: float = 0.1, n_samples: int = 20, **kwargs):
        super().__init__(*args, **kwargs)
        self.dropout, self.n_samples = dropout, n_samples

    def _build(self, n_channels, t_obs):
        h = self.hidden
        return nn.Sequential(
            nn.Flatten(),
            nn.Linear(n_channels * t_obs, h), nn.ReLU(), nn.Dropout(self.dropout),
            nn.Linear(h, h), nn.ReLU(), nn.Dropout(self.dropout),
            nn.Linear(h, self.horizon * 6), nn.Unflatten(1, (self.horizon, 6)),
        )

    def sample(self, X, k: int | None = None) -> np.ndarray:
        """(K, N, horizon, 6) futures, one per dropout mask."""
        if self.net is None:
            raise RuntimeError("BayesianMLPBaseline.sample called before fit")
        X = np.asarray(X, np.float32)
        Xr, p0 = to_relative(X)
        xn = torch.from_numpy(self.x_norm(Xr))
        self.net.train()  # keeps dropout active
        try:
            with torch.no_grad():
                return np.stack([self._to_absolute(self.net(xn), p0) for _ in range(k or self.n_samples)])
        finally:
            self.net.eval()

    def predict(self, X) -> np.ndarray:
        return self.sample(X).mean(axis=0)
