"""What happens at an intent change: each method's error against the time since the scripted human
changed intent, and how soon it recovers.

The HIE reads the human's force, which leads the motion it causes; a kinematic predictor sees the new
intent only once the hand has moved. If the force helps, the HIE's error after a change falls back
sooner than the kinematic baselines'.
"""

from __future__ import annotations

import numpy as np

from .intent_metrics import position_errors_mm

BIN_S = 0.1  # the frames' spacing (10 Hz)
WINDOW_S = 1.0
HORIZON_SAMPLES = 50  # error over the next 0.5 s of 100 Hz future


def frame_errors(pred: np.ndarray, true: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(N,) mean position error (mm) over each frame's next 0.5 s."""
    e = position_errors_mm(pred[:, :HORIZON_SAMPLES], true[:, :HORIZON_SAMPLES])
    valid = mask[:, :HORIZON_SAMPLES] > 0
    return (e * valid).sum(1) / np.maximum(valid.sum(1), 1)


def error_after_change(errors: np.ndarray, since_change_s: np.ndarray) -> list[dict]:
    """[{t_s, frames, error_mm}] per 0.1 s bin of the time since the latest change (0 .. 1 s)."""
    rows = []
    for k in range(int(round(WINDOW_S / BIN_S))):
        keep = np.isfinite(since_change_s) & np.isclose(since_change_s, k * BIN_S)
        if keep.any():
            rows.append({"t_s": round(k * BIN_S, 2), "frames": int(keep.sum()), "error_mm": float(errors[keep].mean())})
    return rows


def recovery_time_s(curve: list[dict]) -> float:
    """The first time after the error's peak at which it has fallen by half of the peak's excess over the
    curve's last value; NaN when it never does within the window."""
    errors = np.array([r["error_mm"] for r in curve])
    if len(errors) < 2:
        return float("nan")
    peak = int(errors.argmax())
    threshold = errors[-1] + 0.5 * (errors[peak] - errors[-1])
    after = np.flatnonzero(errors[peak:] <= threshold)
    return float(curve[peak + after[0]]["t_s"]) if len(after) else float("nan")
