"""GPT-style Transformer decoder fusing the modality tokens (BAKU's trunk).

Tokens are ordered [task, views..., state, force, Z, track, action]; a causal mask lets
each token attend only to itself and earlier tokens, so the action token, last in
its step, sees every observation of its step and no later data.
"""

import torch
from torch import Tensor, nn


class CausalTransformer(nn.Module):
    def __init__(self, dim: int, heads: int, layers: int, dim_feedforward: int, dropout: float, max_tokens: int):
        super().__init__()
        self.position = nn.Parameter(torch.randn(max_tokens, dim) * 0.02)
        layer = nn.TransformerEncoderLayer(dim, heads, dim_feedforward, dropout, activation="gelu",
                                           batch_first=True, norm_first=True)
        self.blocks = nn.TransformerEncoder(layer, layers, enable_nested_tensor=False)
        self.norm = nn.LayerNorm(dim)

    def forward(self, tokens: Tensor) -> Tensor:
        """(B, N, D) -> (B, N, D); output i depends on tokens 0..i only."""
        n = tokens.shape[1]
        mask = nn.Transformer.generate_square_subsequent_mask(n, device=tokens.device, dtype=tokens.dtype)
        return self.norm(self.blocks(tokens + self.position[:n], mask=mask, is_causal=True))
