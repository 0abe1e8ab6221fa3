"""Proprioception encoder: a 2-layer MLP, (B, D_state) -> (B, D)."""

from torch import Tensor, nn


class StateEncoder(nn.Module):
    def __init__(self, in_dim: int, out_dim: int):
        super().__init__()
        self.mlp = nn.Sequential(nn.Linear(in_dim, out_dim), nn.GELU(), nn.Linear(out_dim, out_dim))

    def forward(self, state: Tensor) -> Tensor:
        return self.mlp(state)
