"""The LeRobot 0.6.1 workarounds: same results as LeRobot's own code, and applied only where IDAGC is built."""

import subprocess
import sys

import pytest
import torch
from lerobot.datasets.dataset_reader import DatasetReader

from lerobot_policy_idagc import lerobot_compat


def items(dataset, indices, query) -> list[dict]:
    previous = DatasetReader._query_hf_dataset
    DatasetReader._query_hf_dataset = query
    try:
        return [dataset[i] for i in indices]
    finally:
        DatasetReader._query_hf_dataset = previous


@pytest.mark.parametrize("episodes", [None, [1, 3]], ids=["all episodes", "episode subset"])
def test_columns_only_query_matches_lerobot(recorded_dataset, episodes):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    repo_id, root = recorded_dataset
    # Offsets past both episode ends exercise LeRobot's clamping and padding flags too.
    deltas = {"action": [i / 10 for i in range(-2, 40)], "observation.state": [-0.1, 0.0]}
    dataset = LeRobotDataset(repo_id, root=root, episodes=episodes, delta_timestamps=deltas)
    indices = [0, 1, len(dataset) // 2, len(dataset) - 1]
    lerobot_compat.use_column_reads()  # remembers LeRobot's reader
    original = lerobot_compat._original_query
    assert original is not lerobot_compat.query_columns_only
    expected = items(dataset, indices, original)
    got = items(dataset, indices, lerobot_compat.query_columns_only)
    for want, have in zip(expected, got, strict=True):
        assert want.keys() == have.keys()
        assert want["action"].shape == (42, 7)
        for key, value in want.items():
            if isinstance(value, torch.Tensor):
                assert torch.equal(value, have[key]), key


PROBE = """
from lerobot.datasets.dataset_reader import DatasetReader
from lerobot.processor import converters
import lerobot_policy_idagc
from lerobot_policy_idagc import lerobot_compat
from lerobot.policies.act.configuration_act import ACTConfig
ACTConfig()
print("after import and ACT:", DatasetReader._query_hf_dataset is lerobot_compat.query_columns_only,
      "intent.mode" in converters._COMPLEMENTARY_KEYS)
lerobot_policy_idagc.IDAGCConfig()
print("after IDAGCConfig:", DatasetReader._query_hf_dataset is lerobot_compat.query_columns_only,
      "intent.mode" in converters._COMPLEMENTARY_KEYS)
"""


def test_the_workarounds_apply_where_idagc_is_built_not_where_the_plugin_is_imported():
    """Another policy trained beside the installed plugin (ACT here) keeps LeRobot's reader and converters."""
    result = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "after import and ACT: False False" in result.stdout
    assert "after IDAGCConfig: True True" in result.stdout
