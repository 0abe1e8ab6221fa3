"""The future-intent label of each frame, assembled from the history windows of the later frames.

Frame t's history window holds 100 Hz samples 10t-(T_obs-1) .. 10t (row -1 is the frame's own time), so
the newest `stride` rows of every window tile one continuous 100 Hz stream of the episode. The label of
frame t is that stream's samples 10t+1 .. 10t+T_fut: they sit in the windows of frames t+1 .. t+T_fut/10.
Past the episode's last sample the last one is held and the mask is 0.
"""

import numpy as np


def sample_stride(fps: int, sensor_rate_hz: int) -> int:
    """How many sensor samples lie between two dataset frames."""
    if fps <= 0 or sensor_rate_hz <= 0 or sensor_rate_hz % fps:
        raise ValueError(f"the sensor rate ({sensor_rate_hz} Hz) must be a positive multiple of the fps ({fps})")
    return sensor_rate_hz // fps


def episode_stream(windows: np.ndarray, stride: int) -> np.ndarray:
    """The episode's 100 Hz samples 0 .. stride*(N-1) (sample stride*t is frame t's time) from its N windows."""
    if windows.ndim != 3 or windows.shape[0] == 0:
        raise ValueError(f"expected history windows of shape (frames >= 1, T_obs, channels), got {windows.shape}")
    if windows.shape[1] < stride:
        raise ValueError(f"windows of {windows.shape[1]} samples cannot tile a stream with stride {stride}")
    # Frame 0 gives its own-time sample; each later frame t its newest `stride` rows, samples 10(t-1)+1 .. 10t.
    return np.concatenate([windows[0, -1:, :], windows[1:, -stride:, :].reshape(-1, windows.shape[2])], axis=0)


def future_labels(windows: np.ndarray, t_fut: int, stride: int) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame future windows (N, t_fut, C) and their validity mask (N, t_fut) of one episode.

    `windows` are the episode's history windows (N, T_obs, C) in frame order.
    """
    if t_fut <= 0:
        raise ValueError(f"t_fut must be positive, got {t_fut}")
    stream = episode_stream(windows, stride)
    last_sample = len(stream) - 1
    wanted = stride * np.arange(len(windows))[:, None] + np.arange(1, t_fut + 1)[None, :]
    future = stream[np.minimum(wanted, last_sample)]
    return future.astype(np.float32), (wanted <= last_sample).astype(np.float32)
