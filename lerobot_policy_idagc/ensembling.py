"""Exponential temporal ensembling of overlapping action chunks (ACT).

At every step the policy predicts a chunk a_t, a_{t+1}, ..., a_{t+K-1}. The action
executed at step t averages every prediction made for t so far,

    a_t = sum_i w_i a_t^(i) / sum_i w_i,   w_i = exp(-m * i),

where i = 0 is the oldest prediction (m > 0 weighs old predictions most, which
smooths the motion; m < 0 favours new ones). Online, the newest prediction for a
step that already has n predictions gets weight exp(-m * n), so a running weighted
sum and weight total per future step reproduce the offline average exactly.
"""

import torch
from torch import Tensor


class TemporalEnsembler:
    def __init__(self, coeff: float, chunk_size: int):
        self.coeff, self.chunk_size = coeff, chunk_size
        self.reset()

    def reset(self) -> None:
        self.weighted_sum: Tensor | None = None  # (B, K, A): slot j is step t + j
        self.weight_total: Tensor | None = None  # (K,)
        self.count: Tensor | None = None  # (K,) predictions per slot so far

    def update(self, chunk: Tensor) -> Tensor:
        """Add the chunk (B, K, A) predicted now; return the ensembled action for now, (B, A)."""
        if self.weighted_sum is None:
            self.weighted_sum = torch.zeros_like(chunk)
            self.weight_total = torch.zeros(self.chunk_size, device=chunk.device, dtype=chunk.dtype)
            self.count = torch.zeros(self.chunk_size, device=chunk.device, dtype=chunk.dtype)
        weights = torch.exp(-self.coeff * self.count)  # the new chunk is the newest for every slot
        self.weighted_sum = self.weighted_sum + weights[None, :, None] * chunk
        self.weight_total = self.weight_total + weights
        self.count = self.count + 1
        action = self.weighted_sum[:, 0] / self.weight_total[0]
        self._shift()
        return action

    def _shift(self) -> None:
        """Drop the executed step; the slot entering at the end has no prediction yet."""
        self.weighted_sum = torch.cat([self.weighted_sum[:, 1:], torch.zeros_like(self.weighted_sum[:, :1])], dim=1)
        self.weight_total = torch.cat([self.weight_total[1:], torch.zeros_like(self.weight_total[:1])])
        self.count = torch.cat([self.count[1:], torch.zeros_like(self.count[:1])])
