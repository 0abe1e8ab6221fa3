"""Numeric columns of a LeRobotDataset read straight from its parquet files.

The intent evaluations only need the 100 Hz windows and labels, not the
videos, so reading the parquet files directly is much faster than
`LeRobotDataset.__getitem__` (which decodes frames).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq


def _feature_shapes(root: Path) -> dict[str, tuple[int, ...]]:
    info = json.loads((root / "meta" / "info.json").read_text())
    return {k: tuple(v["shape"]) for k, v in info["features"].items()}


def _to_numpy(column: pa.ChunkedArray, shape: tuple[int, ...]) -> np.ndarray:
    arr = column.combine_chunks()
    while pa.types.is_list(arr.type) or pa.types.is_fixed_size_list(arr.type) or pa.types.is_large_list(arr.type):
        arr = arr.flatten()
    flat = arr.to_numpy(zero_copy_only=False)
    n = len(column)
    return flat.reshape(n) if shape in ((), (1,)) else flat.reshape((n, *shape))


def has_feature(root: str | Path, key: str) -> bool:
    """Whether the dataset at `root` has the feature `key` (datasets recorded before it was added lack it)."""
    return key in _feature_shapes(Path(root))


def load_columns(root: str | Path, keys: list[str]) -> dict[str, np.ndarray]:
    """{key: array (N, *shape)} over every frame of the dataset at `root`, in index order."""
    root = Path(root)
    shapes = _feature_shapes(root)
    missing = [k for k in keys if k not in shapes]
    if missing:
        raise KeyError(f"{root} has no feature(s) {missing}; it has {sorted(shapes)}")
    files = sorted((root / "data").glob("*/*.parquet"))
    if not files:
        raise FileNotFoundError(f"no parquet files under {root / 'data'}: is it a LeRobotDataset v3 root?")
    table = pa.concat_tables([pq.read_table(f, columns=[*keys, "index"]) for f in files])
    order = np.argsort(table.column("index").to_numpy())
    return {k: _to_numpy(table.column(k), shapes[k])[order] for k in keys}


def episode_split(episode_index: np.ndarray, test_fraction: float = 0.2, seed: int = 0) -> np.ndarray:
    """Boolean mask of test frames: whole episodes, a seeded `test_fraction` of them (the paper's 80/20)."""
    episodes = np.unique(episode_index)
    if len(episodes) < 2:
        raise ValueError(f"an episode split needs at least 2 episodes, got {len(episodes)}")
    n_test = min(len(episodes) - 1, max(1, int(round(test_fraction * len(episodes)))))
    test = np.random.default_rng(seed).choice(episodes, size=n_test, replace=False)
    return np.isin(episode_index, test)
