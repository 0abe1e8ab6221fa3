"""The label function and the feature spec, on hand-made windows (no simulator needed)."""

import numpy as np
import pytest

from lerobot_env_ur5hrc.recording.features import (
    CAMERA_KEYS,
    FUTURE_LENGTH,
    HISTORY_KEYS,
    LABEL_KEYS,
    dataset_features,
)
from lerobot_env_ur5hrc.recording.labels import episode_stream, future_labels, sample_stride

STRIDE = 10
T_OBS = 50


def windows_of(stream: np.ndarray, num_frames: int, t_obs: int = T_OBS) -> np.ndarray:
    """History windows cut from a 100 Hz stream whose index 0 is frame 0's time (earlier samples held)."""
    padded = np.concatenate([np.repeat(stream[:1], t_obs - 1, axis=0), stream], axis=0)
    return np.stack([padded[STRIDE * t : STRIDE * t + t_obs] for t in range(num_frames)])


@pytest.fixture
def random_episode():
    rng = np.random.default_rng(7)
    num_frames = 23
    stream = rng.normal(size=(STRIDE * (num_frames - 1) + 1, 6)).astype(np.float32)
    return stream, windows_of(stream, num_frames)


def test_stream_is_rebuilt_from_the_windows(random_episode):
    stream, windows = random_episode
    np.testing.assert_array_equal(episode_stream(windows, STRIDE), stream)


def test_future_equals_the_later_windows_it_was_taken_from(random_episode):
    _, windows = random_episode
    future, mask = future_labels(windows, FUTURE_LENGTH, STRIDE)
    num_frames = len(windows)
    assert future.shape == (num_frames, FUTURE_LENGTH, 6) and mask.shape == (num_frames, FUTURE_LENGTH)
    checked = 0
    for t in range(num_frames):
        for k in range(1, FUTURE_LENGTH + 1):
            later = t + -(-k // STRIDE)  # the first frame whose window holds sample 10t + k
            if later >= num_frames:
                assert mask[t, k - 1] == 0
                continue
            row = T_OBS - 1 - (STRIDE * later - (STRIDE * t + k))
            np.testing.assert_array_equal(future[t, k - 1], windows[later, row])
            assert mask[t, k - 1] == 1
            checked += 1
    assert checked > 0


def test_past_the_end_the_last_sample_is_held_and_masked(random_episode):
    stream, windows = random_episode
    future, mask = future_labels(windows, FUTURE_LENGTH, STRIDE)
    last_frame = len(windows) - 1
    assert not mask[last_frame].any()
    np.testing.assert_array_equal(future[last_frame], np.broadcast_to(stream[-1], future[last_frame].shape))
    # Frame t sees 10 * (N-1-t) real future samples.
    np.testing.assert_array_equal(mask.sum(axis=1), np.minimum(STRIDE * (last_frame - np.arange(len(windows))), 100))


def test_a_one_frame_episode_holds_its_own_sample():
    window = np.arange(T_OBS * 6, dtype=np.float32).reshape(1, T_OBS, 6)
    future, mask = future_labels(window, FUTURE_LENGTH, STRIDE)
    np.testing.assert_array_equal(future[0], np.broadcast_to(window[0, -1], (FUTURE_LENGTH, 6)))
    assert not mask.any()


@pytest.mark.parametrize(
    "windows, t_fut, stride, message",
    [
        (np.zeros((5, 6)), 100, 10, "frames >= 1, T_obs, channels"),
        (np.zeros((0, 50, 6)), 100, 10, "frames >= 1, T_obs, channels"),
        (np.zeros((5, 8, 6)), 100, 10, "cannot tile"),
        (np.zeros((5, 50, 6)), 0, 10, "t_fut must be positive"),
    ],
)
def test_bad_windows_are_refused_with_the_reason(windows, t_fut, stride, message):
    with pytest.raises(ValueError, match=message):
        future_labels(windows, t_fut, stride)


def test_sample_stride_needs_a_multiple_of_the_frame_rate():
    assert sample_stride(10, 100) == 10
    with pytest.raises(ValueError, match="multiple of the fps"):
        sample_stride(10, 105)


@pytest.mark.parametrize("use_videos", [True, False])
def test_feature_spec_follows_the_contract(use_videos):
    features = dataset_features(t_obs=T_OBS, image_size=64, use_videos=use_videos)
    assert all(ft.get("names") for ft in features.values())
    for key in CAMERA_KEYS:
        assert features[key]["names"] == ["height", "width", "channels"]
        assert features[key]["shape"] == (64, 64, 3)
        assert features[key]["dtype"] == ("video" if use_videos else "image")
    for key in HISTORY_KEYS:
        assert features[key]["shape"] == (T_OBS, 6) and features[key]["info"]["rate_hz"] == 100
    # Labels must stay outside observation.*, else LeRobot makes them policy inputs.
    assert all(key.startswith("intent.") for key in LABEL_KEYS)
    assert features["intent.future"]["shape"] == (FUTURE_LENGTH, 6)
    assert features["intent.mode"]["dtype"] == "int64" and features["intent.mode"]["shape"] == (1,)


def test_windows_shorter_than_a_frame_period_are_refused():
    with pytest.raises(ValueError, match="shorter than one frame period"):
        dataset_features(t_obs=5, image_size=64, use_videos=False)
