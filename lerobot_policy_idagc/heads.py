"""Output heads: the MLP action head (BAKU), the collaboration-mode classifier, the auxiliary goal head."""

from torch import Tensor, nn


class ActionHead(nn.Module):
    """Action-token feature (B, D) -> action chunk (B, chunk, A)."""

    def __init__(self, dim: int, hidden: int, chunk_size: int, action_dim: int):
        super().__init__()
        self.chunk_size, self.action_dim = chunk_size, action_dim
        self.mlp = nn.Sequential(nn.Linear(dim, hidden), nn.GELU(), nn.Linear(hidden, hidden), nn.GELU(),
                                 nn.Linear(hidden, chunk_size * action_dim))

    def forward(self, feature: Tensor) -> Tensor:
        return self.mlp(feature).view(-1, self.chunk_size, self.action_dim)


class ModeHead(nn.Module):
    """Observation tokens (B, N, D) -> mode logits (B, num_modes).

    It reads the encoder tokens, not the trunk output, because its decision gates the
    intent encoder whose latent Z is itself a trunk input.
    """

    def __init__(self, dim: int, num_tokens: int, hidden: int, num_modes: int):
        super().__init__()
        self.mlp = nn.Sequential(nn.Flatten(), nn.Linear(num_tokens * dim, hidden), nn.GELU(),
                                 nn.Linear(hidden, num_modes))

    def forward(self, tokens: Tensor) -> Tensor:
        return self.mlp(tokens)


class GoalHead(nn.Module):
    """View and state tokens (B, N, D) -> the scene goal relative to the EE (B, 3), a training-only target.

    It reads the encoder tokens, so its loss reaches the vision encoder directly: the views must show
    where the goal is, not only what the trunk happens to need of them.
    """

    def __init__(self, dim: int, num_tokens: int, hidden: int):
        super().__init__()
        self.mlp = nn.Sequential(nn.Flatten(), nn.Linear(num_tokens * dim, hidden), nn.GELU(), nn.Linear(hidden, 3))

    def forward(self, tokens: Tensor) -> Tensor:
        return self.mlp(tokens)
