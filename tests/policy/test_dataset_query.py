"""Column-only action-chunk reads return what LeRobot's own reader returns, on a real recording."""

import pytest
import torch

from lerobot_policy_idagc import dataset_query


def items(dataset, indices, query) -> list[dict]:
    previous = dataset_query.DatasetReader._query_hf_dataset
    dataset_query.DatasetReader._query_hf_dataset = query
    try:
        return [dataset[i] for i in indices]
    finally:
        dataset_query.DatasetReader._query_hf_dataset = previous


@pytest.mark.parametrize("episodes", [None, [1, 3]], ids=["all episodes", "episode subset"])
def test_columns_only_query_matches_lerobot(recorded_dataset, episodes):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    repo_id, root = recorded_dataset
    # Offsets past both episode ends exercise LeRobot's clamping and padding flags too.
    deltas = {"action": [i / 10 for i in range(-2, 40)], "observation.state": [-0.1, 0.0]}
    dataset = LeRobotDataset(repo_id, root=root, episodes=episodes, delta_timestamps=deltas)
    indices = [0, 1, len(dataset) // 2, len(dataset) - 1]
    expected = items(dataset, indices, dataset_query.ORIGINAL_QUERY)
    got = items(dataset, indices, dataset_query.query_columns_only)
    for want, have in zip(expected, got, strict=True):
        assert want.keys() == have.keys()
        assert want["action"].shape == (42, 7)
        for key, value in want.items():
            if isinstance(value, torch.Tensor):
                assert torch.equal(value, have[key]), key


def test_plugin_import_installs_the_columns_only_query(monkeypatch):
    assert dataset_query.DatasetReader._query_hf_dataset is dataset_query.query_columns_only
    monkeypatch.setenv("IDAGC_LEROBOT_QUERY", "1")
    monkeypatch.setattr(dataset_query.DatasetReader, "_query_hf_dataset", dataset_query.ORIGINAL_QUERY)
    assert not dataset_query.install()
    assert dataset_query.DatasetReader._query_hf_dataset is dataset_query.ORIGINAL_QUERY
