"""Saving an episode's camera PNGs into its parquet rows in one batch instead of row by row.

LeRobot 0.6.1's `embed_images` (lerobot/datasets/io_utils.py, line 115) calls
`dataset.map(embed_table_storage, batched=False)`: one Arrow table per frame, each rebuilding the
features from the schema, which took about 40 % of a 64 px recording. `embed_table_storage` works on a
table of any length, so the batched map writes the same rows.
"""

import contextlib

import datasets
from datasets.table import embed_table_storage


def embed_images_batched(dataset: datasets.Dataset) -> datasets.Dataset:
    format = dataset.format
    dataset = dataset.with_format("arrow").map(embed_table_storage, batched=True)
    return dataset.with_format(**format)


@contextlib.contextmanager
def batched_image_embedding():
    """Within the block the dataset writer embeds images per episode; a LeRobot without that writer hook is
    left as it is."""
    try:
        from lerobot.datasets import dataset_writer
    except ImportError:
        dataset_writer = None
    original = getattr(dataset_writer, "embed_images", None)
    if original is None:
        yield
        return
    dataset_writer.embed_images = embed_images_batched
    try:
        yield
    finally:
        dataset_writer.embed_images = original
