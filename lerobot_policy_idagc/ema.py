"""An exponential moving average of the network's weights, the one that acts.

lerobot-train calls `policy.update()` after every optimizer step; the average then follows the weights
with decay min(decay, (1 + t) / (10 + t)) at update t, so the first updates are not dominated by the
random initialisation. Averaging the last few hundred iterates smooths the noise of single minibatch
steps, which otherwise decides much of where a short training run ends. The average is a submodule, so
checkpoints save it and `--resume` continues it; a config without it loads the raw weights.
"""

import copy

import torch
from torch import nn


class WeightAverage(nn.Module):
    def __init__(self, network: nn.Module, decay: float):
        super().__init__()
        self.decay = decay
        self.network = copy.deepcopy(network).requires_grad_(False)
        self.register_buffer("updates", torch.zeros((), dtype=torch.long))

    @torch.no_grad()
    def update(self, network: nn.Module) -> None:
        t = self.updates.item()
        decay = min(self.decay, (1 + t) / (10 + t))
        for average, current in zip(self.network.parameters(), network.parameters(), strict=True):
            average.lerp_(current.detach(), 1.0 - decay)
        for average, current in zip(self.network.buffers(), network.buffers(), strict=True):
            average.copy_(current)
        self.updates += 1
