"""Column-only reads for LeRobot's delta-timestamp queries.

LeRobot 0.6.1's `DatasetReader._query_hf_dataset` reads `hf_dataset[key][rows]`.
With `datasets` 4.x that Column formats whole rows, so every action chunk of 11
rows also decodes the 22 camera PNGs of those rows and drops them: on our
64 px datasets about 70 % of what a training sample costs to load. Selecting
the column first returns the same tensors without touching other columns.
`install()` swaps the method in when the plugin is imported (LeRobot imports
plugins before it builds the dataset); `IDAGC_LEROBOT_QUERY=1` keeps LeRobot's.
"""

import os

import torch

try:
    from lerobot.datasets.dataset_reader import DatasetReader
except ImportError:  # another LeRobot layout: leave its reader alone
    DatasetReader = None

ORIGINAL_QUERY = getattr(DatasetReader, "_query_hf_dataset", None)


def query_columns_only(reader, query_indices: dict[str, list[int]]) -> dict[str, torch.Tensor]:
    """`_query_hf_dataset` with the same result, reading only the queried column."""
    result = {}
    for key, rows in query_indices.items():
        if key in reader._meta.video_keys:
            continue  # decoded from the video files by the caller
        if reader._absolute_to_relative_idx is not None:
            rows = [reader._absolute_to_relative_idx[index] for index in rows]
        result[key] = torch.stack(reader.hf_dataset.select_columns([key])[rows][key])
    return result


def install() -> bool:
    """Use `query_columns_only` in LeRobot's reader; False where it was left alone."""
    if ORIGINAL_QUERY is None or os.environ.get("IDAGC_LEROBOT_QUERY") == "1":
        return False
    DatasetReader._query_hf_dataset = query_columns_only
    return True
