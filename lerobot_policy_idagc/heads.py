"""Output heads: the MLP action head (BAKU), and the token head of the mode classifier and the auxiliary goal."""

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


class TokenHead(nn.Module):
    """Encoder tokens (B, N, D) -> MLP -> (B, out_dim): the mode logits, or the auxiliary goal.

    Both read the encoder tokens, not the trunk output: the mode decision gates the intent encoder whose
    latent Z is itself a trunk input, and the goal loss must reach the vision encoder directly.
    """

    def __init__(self, dim: int, num_tokens: int, hidden: int, out_dim: int):
        super().__init__()
        self.mlp = nn.Sequential(nn.Flatten(), nn.Linear(num_tokens * dim, hidden), nn.GELU(),
                                 nn.Linear(hidden, out_dim))

    def forward(self, tokens: Tensor) -> Tensor:
        return self.mlp(tokens)
