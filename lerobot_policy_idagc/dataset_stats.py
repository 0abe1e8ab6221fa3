"""Reading a feature's normalization statistics, for modules that work in dataset units."""

import torch
from torch import Tensor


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
