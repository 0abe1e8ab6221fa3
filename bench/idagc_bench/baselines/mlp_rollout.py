"""Two-layer MLP one-step predictor rolled out over the horizon (Cremer et al. 2020 style).

The network maps the current [xdot, f] to the next step's [x - x_now, xdot];
it is trained on every consecutive pair inside the history windows (and the
step from the window into the future), `batch_size` windows' pairs per step,
then rolled out autoregressively with the force held at its last reading (the
future force is unknown).
"""

import numpy as np
import torch
from torch import nn

from ._torch_base import TorchBaseline


class MLPRolloutBaseline(TorchBaseline):
    def __init__(self, *args, batch_size: int = 80, **kwargs):
        # 80 windows x 50 pairs: ~4000 one-step pairs an update, as many updates an epoch as the others get
        # from their windows' full horizons.
        super().__init__(*args, batch_size=batch_size, **kwargs)

    def _build(self, n_channels, t_obs):
        h = self.hidden
        return nn.Sequential(nn.Linear(n_channels - 3, h), nn.ReLU(), nn.Linear(h, h), nn.ReLU(), nn.Linear(h, 6))

    def _training_data(self, X, Y, mask):
        # Sequence = window followed by the first future step (its force is not known: reuse the last).
        first = np.concatenate([Y[:, :1], X[:, -1:, 6:]], axis=-1)
        seq = np.concatenate([X, first], axis=1)
        inputs = seq[:, :-1, 3:]
        targets = np.concatenate([np.diff(seq[..., :3], axis=1), seq[:, 1:, 3:6]], axis=-1)
        # Steps inside the window are observed; the step into the future counts only where it is valid.
        weights = np.concatenate([np.ones((len(X), X.shape[1] - 1), np.float32), mask[:, :1]], axis=1)
        return inputs, targets, weights

    def predict(self, X) -> np.ndarray:
        if self.net is None:
            raise RuntimeError("MLPRolloutBaseline.predict called before fit")
        X = np.asarray(X, np.float32)
        pos, vel, force = X[:, -1, :3].copy(), X[:, -1, 3:6].copy(), X[:, -1, 6:]
        out = np.empty((len(X), self.horizon, 6), np.float32)
        with torch.no_grad():
            for k in range(self.horizon):
                step = self.net(torch.from_numpy(self.x_norm(np.concatenate([vel, force], -1))))
                step = self.y_norm.inverse(step.numpy())
                pos, vel = pos + step[:, :3], step[:, 3:]
                out[:, k, :3], out[:, k, 3:] = pos, vel
        return out
