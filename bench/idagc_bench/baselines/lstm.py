"""LSTM over the history window + a linear head for the whole horizon (Franceschi et al. 2023 style)."""

from torch import nn

from ._torch_base import TorchBaseline


class _LSTMNet(nn.Module):
    def __init__(self, n_channels: int, hidden: int, horizon: int):
        super().__init__()
        self.lstm = nn.LSTM(n_channels, hidden, num_layers=1, batch_first=True)
        self.head = nn.Linear(hidden, horizon * 6)
        self.horizon = horizon

    def forward(self, x):  # (B, T_obs, C) -> (B, horizon, 6)
        _, (h, _) = self.lstm(x)
        return self.head(h[-1]).view(x.shape[0], self.horizon, 6)


class LSTMBaseline(TorchBaseline):
    def _build(self, n_channels, t_obs):
        return _LSTMNet(n_channels, self.hidden, self.horizon)
