"""A LeRobotDataset made with LeRobot's own API, pushed to the fake hub and loaded back from it."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from huggingface_hub import HfApi

FPS = 10
EPISODE_LENGTHS = (4, 3)
TASKS = ("hand the cube over", "place the cube in the slot")
# The data contract's shapes, shortened windows: a state vector, a 100 Hz F/T window, an action.
FEATURES = {
    "observation.state": {"dtype": "float32", "shape": (13,), "names": None},
    "observation.force": {"dtype": "float32", "shape": (5, 6), "names": None},
    "action": {"dtype": "float32", "shape": (7,), "names": None},
    "intent.mode": {"dtype": "int64", "shape": (1,), "names": None},
}


def _make_tiny_dataset(root, repo_id):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    rng = np.random.default_rng(0)
    dataset = LeRobotDataset.create(repo_id=repo_id, fps=FPS, features=FEATURES, root=root, robot_type="ur5", use_videos=False)
    for episode, length in enumerate(EPISODE_LENGTHS):
        for _ in range(length):
            dataset.add_frame(
                {
                    "observation.state": rng.standard_normal(13).astype(np.float32),
                    "observation.force": rng.standard_normal((5, 6)).astype(np.float32),
                    "action": rng.standard_normal(7).astype(np.float32),
                    "intent.mode": np.array([episode + 1], dtype=np.int64),
                    "task": TASKS[episode],
                }
            )
        dataset.save_episode()
    dataset.finalize()
    return dataset


def _frames(dataset):
    return [dataset[i] for i in range(len(dataset))]


def test_dataset_push_then_load_from_the_hub_into_a_fresh_cache(hub, tmp_path):
    from lerobot.datasets.dataset_metadata import CODEBASE_VERSION
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    local = _make_tiny_dataset(tmp_path / "recorded", "user/tiny_ur5")

    local.push_to_hub()

    api = HfApi()
    files = set(api.list_repo_files("user/tiny_ur5", repo_type="dataset"))
    assert {"README.md", "meta/info.json", "meta/stats.json"} <= files
    assert any(f.startswith("data/") and f.endswith(".parquet") for f in files)
    tags = [t.name for t in api.list_repo_refs("user/tiny_ur5", repo_type="dataset").tags]
    assert tags == [CODEBASE_VERSION]  # LeRobot picks the revision to download from this tag

    downloaded = LeRobotDataset("user/tiny_ur5")  # root=None: the hub copy in the (fresh) LeRobot cache

    assert downloaded.root != local.root and hub.env["HF_LEROBOT_HOME"] in str(downloaded.root)
    assert downloaded.num_episodes == len(EPISODE_LENGTHS) and len(downloaded) == sum(EPISODE_LENGTHS)
    for theirs, ours in zip(_frames(downloaded), _frames(local), strict=True):
        assert theirs["task"] == ours["task"]
        for key in FEATURES:
            torch.testing.assert_close(theirs[key], ours[key], rtol=0, atol=0)
    card = (downloaded.root / "README.md").read_text()
    assert "LeRobot" in card and "ur5" in card


def test_dataset_without_version_tag_on_the_hub_is_refused_with_a_clear_error(hub, tmp_path):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    _make_tiny_dataset(tmp_path / "recorded", "user/untagged").push_to_hub(tag_version=False)

    with pytest.raises(RuntimeError, match="version"):
        LeRobotDataset("user/untagged")
