"""The policy and the recorder keep their own copy of the data contract's names: they must agree."""

from lerobot_env_ur5hrc.recording import features
from lerobot_env_ur5hrc.tasks import base

from lerobot_policy_idagc import keys


def test_the_policy_reads_the_labels_the_recorder_writes():
    assert keys.LABELS == features.LABEL_KEYS
    assert (keys.FUTURE, keys.FUTURE_MASK, keys.MODE) == (features.FUTURE_KEY, features.FUTURE_MASK_KEY,
                                                          features.MODE_KEY)


def test_the_policy_reads_the_windows_the_recorder_writes():
    recorded = features.dataset_features(t_obs=50, image_size=32, use_videos=False)
    for key in (keys.STATE, keys.FORCE, keys.MOTION, keys.HUMAN, keys.ACTION, *keys.LABELS):
        assert key in recorded, key
    assert recorded[keys.FORCE]["shape"] == recorded[keys.HUMAN]["shape"] == (50, 6)


def test_both_sides_number_the_collaboration_modes_alike():
    assert (keys.MODE_AUTONOMOUS, keys.MODE_REMOTE, keys.MODE_PHYSICAL) == (
        base.MODE_AUTONOMOUS, base.MODE_REMOTE, base.MODE_PHYSICAL)
    assert sorted(features.MODE_NAMES) == list(range(keys.NUM_MODES))
