"""The HIE's frame: positions relative to the human's newest tracked position.

The future Y is predicted as the displacement from the track's newest sample
(scaled by `position_scale`, metres), and the past X's positions are expressed
the same way. This makes the intent model translation invariant, and keeps
millimetre errors visible to the loss: in dataset-normalized absolute units
1 mm is under 1% of a standard deviation of the hand's workspace position.
Velocities and forces keep the dataset normalization of the preprocessor.
"""

import torch
from torch import Tensor, nn


def _stats(dataset_stats: dict | None, key: str) -> tuple[Tensor, Tensor] | None:
    stats = (dataset_stats or {}).get(key)
    if stats is None or "mean" not in stats or "std" not in stats:
        return None
    mean = torch.as_tensor(stats["mean"], dtype=torch.float32).reshape(-1)[-6:]
    std = torch.as_tensor(stats["std"], dtype=torch.float32).reshape(-1)[-6:]
    return mean, std.clamp_min(1e-6)


class IntentFrame(nn.Module):
    """Buffers (saved with the policy): the track's and the future label's mean/std, and the position scale."""

    def __init__(self, dataset_stats: dict | None, track_key: str, future_key: str, position_scale: float):
        super().__init__()
        if position_scale <= 0:
            raise ValueError(f"intent_position_scale must be positive, got {position_scale}")
        identity = (torch.zeros(6), torch.ones(6))  # replaced by the saved buffers when loading
        track = _stats(dataset_stats, track_key) or identity
        future = _stats(dataset_stats, future_key) or track
        # Clones: buffers sharing storage would be saved once by safetensors and fail to load.
        self.register_buffer("track_mean", track[0].clone())
        self.register_buffer("track_std", track[1].clone())
        self.register_buffer("future_mean", future[0].clone())
        self.register_buffer("future_std", future[1].clone())
        self.position_scale = position_scale

    def anchor(self, past: Tensor) -> Tensor:
        """Newest track position in metres, (B, 3), from the normalized past (B, T, C >= 3)."""
        return past[:, -1, :3] * self.track_std[:3] + self.track_mean[:3]

    def past(self, past: Tensor) -> Tensor:
        """(B, T, C) normalized -> the same with positions as scaled displacements from the newest one."""
        positions = (past[..., :3] - past[:, -1:, :3]) * self.track_std[:3] / self.position_scale
        return torch.cat([positions, past[..., 3:]], dim=-1)

    def encode_future(self, future: Tensor, anchor: Tensor) -> Tensor:
        """(B, T, 6) metres, m/s -> model units."""
        positions = (future[..., :3] - anchor.unsqueeze(-2)) / self.position_scale
        velocities = (future[..., 3:] - self.future_mean[3:]) / self.future_std[3:]
        return torch.cat([positions, velocities], dim=-1)

    def decode_future(self, y: Tensor, anchor: Tensor) -> Tensor:
        """Model units (..., B, T, 6) with anchor broadcastable to (..., B, 1, 3) -> metres, m/s."""
        positions = y[..., :3] * self.position_scale + anchor.unsqueeze(-2)
        velocities = y[..., 3:] * self.future_std[3:] + self.future_mean[3:]
        return torch.cat([positions, velocities], dim=-1)
