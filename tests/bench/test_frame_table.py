"""Reading numeric columns of a real LeRobotDataset without decoding it, and the episode split."""

import numpy as np
import pytest
from lerobot.datasets.lerobot_dataset import LeRobotDataset

from idagc_bench.frame_table import episode_split, load_columns


@pytest.fixture(scope="module")
def tiny_root(tmp_path_factory):
    root = tmp_path_factory.mktemp("ds") / "tiny"
    features = {
        "observation.force": {"dtype": "float32", "shape": (5, 6), "names": None},
        "intent.mode": {"dtype": "int64", "shape": (1,), "names": ["mode"]},
        "action": {"dtype": "float32", "shape": (2,), "names": ["a", "b"]},
    }
    ds = LeRobotDataset.create("local/tiny", fps=10, features=features, root=root, use_videos=False)
    for ep in range(3):
        for i in range(4):
            window = np.arange(30, dtype=np.float32).reshape(5, 6) + 100 * ep + i
            ds.add_frame({"observation.force": window, "intent.mode": np.array([ep], np.int64),
                          "action": np.array([i, ep], np.float32), "task": "t"})
        ds.save_episode()
    ds.finalize()
    return root


def test_columns_match_lerobot_loader(tiny_root):
    cols = load_columns(tiny_root, ["observation.force", "intent.mode", "action", "episode_index"])
    assert cols["observation.force"].shape == (12, 5, 6) and cols["intent.mode"].shape == (12,)
    ds = LeRobotDataset("local/tiny", root=tiny_root)
    for i in (0, 5, 11):
        item = ds[i]
        np.testing.assert_array_equal(cols["observation.force"][i], item["observation.force"].numpy())
        np.testing.assert_array_equal(cols["action"][i], item["action"].numpy())
        assert cols["intent.mode"][i] == int(item["intent.mode"])


def test_missing_key_is_named(tiny_root):
    with pytest.raises(KeyError, match="observation.human"):
        load_columns(tiny_root, ["observation.human"])


def test_episode_split_keeps_episodes_whole():
    ep = np.repeat(np.arange(10), 7)
    test = episode_split(ep, 0.2, seed=3)
    assert len(np.unique(ep[test])) == 2
    assert not set(ep[test]) & set(ep[~test])
    np.testing.assert_array_equal(test, episode_split(ep, 0.2, seed=3))
    with pytest.raises(ValueError, match="2 episodes"):
        episode_split(np.zeros(5, int))


def test_intent_set_of_a_real_recording(recorded_dataset):
    from idagc_bench.intent_data import episode_profiles, load_intent_set, split_episodes

    _, root = recorded_dataset
    data = load_intent_set(root)
    assert data.X.shape[1:] == (50, 12) and data.Y.shape[1:] == (100, 6)
    physical = data.mode == 2
    # X is the hand track everywhere, with the force in physical interaction only.
    assert np.abs(data.X[physical, :, 6:]).sum() > 0 and not data.X[~physical, :, 6:].any()
    assert set(data.profile) - {""}, "profiles come from the side file"
    assert data.after_change.any() and not data.after_change.all()
    profiles = episode_profiles(root)
    assert sorted(profiles) == sorted(set(data.episode.tolist()))
    split = split_episodes(profiles, 0.25, seed=0)
    train, test = data.of_episodes(split["train_episodes"]), data.of_episodes(split["test_episodes"])
    assert len(train) + len(test) == len(data)
    assert not set(train.episode) & set(test.episode)
