"""Two-layer network adapted online (Cremer et al. 2020, model-free online neuroadaptive control).

Trained offline like the other baselines, then, on each test episode in time order, it takes one gradient
step on every frame whose future has been observed: at 10 Hz frames a horizon of `horizon` 100 Hz samples
(at most 0.1 s) is known one frame later. The weights go back to the offline ones at each episode start.
"""

import copy

import numpy as np
import torch
from torch import nn

from ._torch_base import TorchBaseline, to_relative

FRAME_SAMPLES = 10  # 100 Hz samples between two 10 Hz frames


class OnlineMLPBaseline(TorchBaseline):
    def __init__(self, *args, online_lr: float = 1e-3, **kwargs):
        super().__init__(*args, **kwargs)
        self.online_lr = online_lr

    def _build(self, n_channels, t_obs):
        return nn.Sequential(nn.Flatten(), nn.Linear(n_channels * t_obs, self.hidden), nn.Tanh(),
                             nn.Linear(self.hidden, self.horizon * 6), nn.Unflatten(1, (self.horizon, 6)))

    def predict_frames(self, data) -> np.ndarray:
        """(N, horizon, 6) in the order of `data`, each frame predicted before its own future is known."""
        if self.horizon > FRAME_SAMPLES:
            raise ValueError(f"online adaptation needs the future by the next frame: horizon <= {FRAME_SAMPLES}")
        offline = copy.deepcopy(self.net.state_dict())
        out = np.zeros((len(data), self.horizon, 6), np.float32)
        for episode in np.unique(data.episode):
            rows = np.flatnonzero(data.episode == episode)
            rows = rows[np.argsort(data.index[rows])]
            self.net.load_state_dict(offline)
            optimizer = torch.optim.SGD(self.net.parameters(), lr=self.online_lr)
            for previous, row in zip([None, *rows[:-1]], rows):
                if previous is not None:  # the previous frame's future is known now: adapt on it
                    Xr, Yr, _ = to_relative(data.X[previous:previous + 1], data.Y[previous:previous + 1, :self.horizon])
                    loss = ((self.net(torch.from_numpy(self.x_norm(Xr))) - torch.from_numpy(self.y_norm(Yr))) ** 2).mean()
                    optimizer.zero_grad()
                    loss.backward()
                    optimizer.step()
                with torch.no_grad():
                    out[row] = self.predict(data.X[row:row + 1])[0]
        self.net.load_state_dict(offline)
        return out

    def sample_frames(self, data, k: int):
        return None
