"""The recorder's batched image embedding writes the same parquet rows as LeRobot's row-by-row one."""

import contextlib

import pyarrow.parquet as pq
from lerobot.datasets import dataset_writer

from lerobot_env_ur5hrc.recording import record as record_module
from lerobot_env_ur5hrc.recording.image_embedding import batched_image_embedding, embed_images_batched


def _record(root, monkeypatch, batched: bool):
    if not batched:
        monkeypatch.setattr(record_module, "batched_image_embedding", contextlib.nullcontext)
    record_module.record(record_module.RecordConfig(
        tasks=["PHRIObstacle-v0", "RemoteHandover-v0"], episodes=2, root=root, repo_id="local/embed",
        human_profile="mixed", seed=3, image_size=32, video=False))
    monkeypatch.undo()
    return pq.read_table(next((root / "data").rglob("*.parquet")))


def test_batched_embedding_writes_lerobots_rows(tmp_path, monkeypatch):
    batched = _record(tmp_path / "batched", monkeypatch, batched=True)
    lerobot = _record(tmp_path / "lerobot", monkeypatch, batched=False)
    assert batched.num_rows > 0 and batched.equals(lerobot)
    assert isinstance(batched.column("observation.images.front")[0].as_py()["bytes"], bytes)


def test_patch_is_scoped_to_the_block():
    original = dataset_writer.embed_images
    with batched_image_embedding():
        assert dataset_writer.embed_images is embed_images_batched
    assert dataset_writer.embed_images is original
