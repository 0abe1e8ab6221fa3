"""Workarounds for LeRobot 0.6.1, in one place, each naming the LeRobot code it works around.

Both are applied by `apply_for_idagc`, which `IDAGCConfig` calls: only a process that builds an IDAGC
config (trains or evaluates IDAGC) gets them. Other policies in the process keep LeRobot's own code unless
the user opts in with `use_column_reads()`. docs/upstream/ holds the issue text for each.

1. Training labels through the processors. `lerobot.processor.converters` (0.6.1, lines 156-167) keeps
   only `observation.*`, `action`, `*_is_pad` and the fixed tuple `_COMPLEMENTARY_KEYS` when a batch
   becomes a transition, so every other dataset key (`intent.future`, `intent.mode`) is dropped before
   `policy.forward`, and no hook adds keys (a saved pipeline reloads with the default converters). The
   label keys are appended to that tuple; they then travel as complementary data, never normalized.
2. Column-only chunk reads. `DatasetReader._query_hf_dataset` (lerobot/datasets/dataset_reader.py,
   0.6.1, line 253) reads `hf_dataset[key][rows]`; with `datasets` 4.x that formats whole rows, so every
   10-step action chunk also decodes the 10 rows' camera PNGs and drops them (about 70 % of what a 64 px
   training sample costs). Selecting the column first returns the same tensors.
"""

import importlib.metadata
import logging

import torch

logger = logging.getLogger(__name__)

SUPPORTED_LEROBOT = "0.6.1"
_original_query = None


def check_lerobot_version() -> bool:
    """True on the LeRobot these workarounds were written for; otherwise a warning, once per process."""
    version = importlib.metadata.version("lerobot")
    if version != SUPPORTED_LEROBOT and not getattr(check_lerobot_version, "warned", False):
        check_lerobot_version.warned = True
        logger.warning("lerobot_policy_idagc was written for LeRobot %s, found %s: its workarounds "
                       "(lerobot_compat.py) may no longer fit; check whether they are still needed.",
                       SUPPORTED_LEROBOT, version)
    return version == SUPPORTED_LEROBOT


def keep_keys_through_processors(label_keys) -> None:
    """Workaround 1: the label keys survive LeRobot's batch-to-transition converters."""
    from lerobot.processor import converters

    if not hasattr(converters, "_COMPLEMENTARY_KEYS"):
        raise RuntimeError("lerobot.processor.converters has no _COMPLEMENTARY_KEYS in this LeRobot version: "
                           "IDAGC's training labels would be dropped; see lerobot_policy_idagc/lerobot_compat.py.")
    missing = tuple(k for k in label_keys if k not in converters._COMPLEMENTARY_KEYS)
    if missing:
        converters._COMPLEMENTARY_KEYS = (*converters._COMPLEMENTARY_KEYS, *missing)


def _column(reader, key: str):
    """`reader.hf_dataset` reduced to `key`, made once per dataset: `select_columns` deep-copies the table's
    metadata and fingerprints the result, which cost more than the read itself when done per sample."""
    cache = reader.__dict__.setdefault("_idagc_columns", {})
    source, column = cache.get(key, (None, None))
    if source is not reader.hf_dataset:
        column = reader.hf_dataset.select_columns([key])
        cache[key] = (reader.hf_dataset, column)
    return column


def query_columns_only(reader, query_indices: dict[str, list[int]]) -> dict[str, torch.Tensor]:
    """`DatasetReader._query_hf_dataset` with the same result, reading only the queried column."""
    result = {}
    for key, rows in query_indices.items():
        if key in reader._meta.video_keys:
            continue  # decoded from the video files by the caller
        if reader._absolute_to_relative_idx is not None:
            rows = [reader._absolute_to_relative_idx[index] for index in rows]
        result[key] = torch.stack(_column(reader, key)[rows][key])
    return result


def use_column_reads() -> bool:
    """Workaround 2, for every LeRobotDataset of the process; False where this LeRobot has no such reader."""
    global _original_query
    try:
        from lerobot.datasets.dataset_reader import DatasetReader
    except ImportError:
        return False
    if not hasattr(DatasetReader, "_query_hf_dataset"):
        return False
    if _original_query is None:
        _original_query = DatasetReader._query_hf_dataset
    DatasetReader._query_hf_dataset = query_columns_only
    return True


def use_lerobot_reads() -> None:
    """Undo `use_column_reads` (LeRobot's own reader again)."""
    if _original_query is not None:
        from lerobot.datasets.dataset_reader import DatasetReader

        DatasetReader._query_hf_dataset = _original_query


def apply_for_idagc(label_keys) -> None:
    """Both workarounds, where IDAGC is built: its labels must survive, and its chunk reads are column-only."""
    check_lerobot_version()
    keep_keys_through_processors(label_keys)
    use_column_reads()
