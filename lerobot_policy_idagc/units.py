"""The dataset statistics IDAGC needs to work in metres, m/s, rad and N, kept in one place.

LeRobot's preprocessor normalizes every input with the dataset's mean and std. The action anchor, the
intent frame and compliance reason in physical units, so they undo that normalization with these
buffers, which are saved with the policy: a loaded checkpoint needs no dataset.
"""

import torch
from torch import Tensor, nn

from . import keys

IDENTITY = (torch.zeros(6), torch.ones(6))  # replaced by the saved buffers when a checkpoint loads


def mean_std(dataset_stats: dict | None, key: str, index=slice(None)) -> tuple[Tensor, Tensor] | None:
    """The feature's flattened mean and std at `index`, or None without stats.

    A (T, C) window may carry per-sample (T, C) or per-channel (C,) stats: `slice(-C, None)` reads
    the newest sample's (or the channels') either way.
    """
    stats = (dataset_stats or {}).get(key)
    if stats is None or "mean" not in stats or "std" not in stats:
        return None
    mean = torch.as_tensor(stats["mean"], dtype=torch.float32).reshape(-1)[index]
    std = torch.as_tensor(stats["std"], dtype=torch.float32).reshape(-1)[index]
    return mean, std


class DatasetUnits(nn.Module):
    """Buffers `<name>_mean`, `<name>_std` of: the anchored state dimensions (`state`), the first anchored
    action dimensions (`action`), the HIE's track window (`track`), the future label (`future`, the track's
    where absent) and the force window (`force`)."""

    def __init__(self, dataset_stats: dict | None, anchor_state_indices: list[int], track_key: str):
        super().__init__()
        n = len(anchor_state_indices)
        ones = (torch.zeros(n), torch.ones(n))
        track = _window(dataset_stats, track_key) or IDENTITY
        future = _window(dataset_stats, keys.FUTURE) or track
        force = mean_std(dataset_stats, keys.FORCE, slice(-6, None)) or IDENTITY
        for name, (mean, std) in {
            "state": mean_std(dataset_stats, keys.STATE, list(anchor_state_indices)) or ones,
            "action": mean_std(dataset_stats, keys.ACTION, list(range(n))) or ones,
            "track": track, "future": future, "force": force,
        }.items():
            # Clones: buffers sharing storage would be saved once by safetensors and fail to load.
            self.register_buffer(f"{name}_mean", mean.clone())
            self.register_buffer(f"{name}_std", std.clone())

    def wrench(self, force: Tensor) -> Tensor:
        """A normalized F/T window (..., 6) in N and Nm, still in the sensor's frame."""
        return force * self.force_std + self.force_mean


def _window(dataset_stats: dict | None, key: str) -> tuple[Tensor, Tensor] | None:
    """A window's per-channel mean and std, the std floored: a constant channel must not divide by 0."""
    stats = mean_std(dataset_stats, key, slice(-6, None))
    return None if stats is None else (stats[0], stats[1].clamp_min(1e-6))
