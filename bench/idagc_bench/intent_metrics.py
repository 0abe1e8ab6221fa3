"""Intent-estimation metrics (the IDAGC paper's Table II, plus ADE/FDE).

Trajectories are arrays (N, T, D) whose first three channels are positions in
metres (D may carry velocities after them, which are ignored). Step t of a
predicted future is the sample (t + 1) / rate seconds ahead, so at 100 Hz the
horizon of h seconds is the first round(h * rate) steps. All errors come back
in millimetres.

Definitions used throughout the project:
- per-step error e[n, t] = || pred[n, t, :3] - true[n, t, :3] ||;
- e_avg = mean of e over every valid (n, t) of the test set, e_max = its max;
- ADE@h = mean over n of the mean of e[n, :h]; FDE@h = mean over n of e[n, h-1];
- minADE_K@h = mean over n of the smallest ADE@h among K sampled futures.
A ``mask`` (N, T) marks valid future steps (1) and padding past an episode's
end (0); padded steps never count, and a horizon step that is padding drops
that trajectory from the FDE at that horizon.
"""

from __future__ import annotations

import numpy as np

HORIZONS_S = (0.1, 0.5, 1.0)


def position_errors_mm(pred: np.ndarray, true: np.ndarray) -> np.ndarray:
    """e[n, t] in mm for (N, T, D>=3) arrays (or (K, N, T, D) predictions against (N, T, D))."""
    pred, true = np.asarray(pred, dtype=np.float64), np.asarray(true, dtype=np.float64)
    if true.ndim != 3 or true.shape[-1] < 3:
        raise ValueError(f"true trajectories must be (N, T, D>=3), got {true.shape}")
    if pred.shape[-3:-1] != true.shape[:2] or pred.shape[-1] < 3:
        raise ValueError(f"prediction shape {pred.shape} does not match truth {true.shape}")
    return 1000.0 * np.linalg.norm(pred[..., :3] - true[..., :3], axis=-1)


def _mask_or_ones(mask, shape) -> np.ndarray:
    if mask is None:
        return np.ones(shape, dtype=bool)
    mask = np.asarray(mask) > 0
    if mask.shape != shape:
        raise ValueError(f"mask shape {mask.shape} does not match trajectories {shape}")
    return mask


def horizon_steps(horizon_s: float, rate_hz: float, n_steps: int) -> int:
    steps = int(round(horizon_s * rate_hz))
    if not 1 <= steps <= n_steps:
        raise ValueError(f"horizon {horizon_s} s at {rate_hz} Hz is {steps} steps; the prediction has {n_steps}")
    return steps


def error_summary(pred, true, mask=None) -> dict:
    """e_avg and e_max (mm) over all valid steps."""
    e = position_errors_mm(pred, true)
    valid = _mask_or_ones(mask, e.shape)
    if not valid.any():
        return {"e_avg_mm": float("nan"), "e_max_mm": float("nan"), "n": 0}
    return {"e_avg_mm": float(e[valid].mean()), "e_max_mm": float(e[valid].max()), "n": int(e.shape[0])}


def ade_fde(pred, true, horizon_s: float, rate_hz: float, mask=None) -> tuple[float, float]:
    """ADE and FDE (mm) over the first ``horizon_s`` seconds."""
    e = position_errors_mm(pred, true)
    valid = _mask_or_ones(mask, e.shape)
    h = horizon_steps(horizon_s, rate_hz, e.shape[1])
    e, valid = e[:, :h], valid[:, :h]
    counts = valid.sum(axis=1)
    has_any = counts > 0
    ade = float(np.mean((e * valid).sum(axis=1)[has_any] / counts[has_any])) if has_any.any() else float("nan")
    end_valid = valid[:, -1]
    fde = float(e[end_valid, -1].mean()) if end_valid.any() else float("nan")
    return ade, fde


def min_ade(samples, true, horizon_s: float, rate_hz: float, mask=None) -> float:
    """minADE_K (mm): ``samples`` is (K, N, T, D); each trajectory keeps its best of K."""
    e = position_errors_mm(samples, true)  # (K, N, T)
    if e.ndim != 3:
        raise ValueError(f"samples must be (K, N, T, D), got {np.shape(samples)}")
    valid = _mask_or_ones(mask, e.shape[1:])
    h = horizon_steps(horizon_s, rate_hz, e.shape[2])
    e, valid = e[:, :, :h], valid[:, :h]
    counts = valid.sum(axis=1)
    has_any = counts > 0
    if not has_any.any():
        return float("nan")
    ade_k = (e * valid).sum(axis=2)[:, has_any] / counts[has_any]  # (K, N')
    return float(ade_k.min(axis=0).mean())


def intent_metrics(pred, true, rate_hz: float, mask=None, samples=None, horizons_s=HORIZONS_S) -> dict:
    """Every intent metric at once, as a flat dict of floats (mm)."""
    out = error_summary(pred, true, mask)
    for h in horizons_s:
        ade, fde = ade_fde(pred, true, h, rate_hz, mask)
        out[f"ade_{h:g}s_mm"], out[f"fde_{h:g}s_mm"] = ade, fde
        if samples is not None:
            out[f"min_ade_{h:g}s_mm"] = min_ade(samples, true, h, rate_hz, mask)
    return out
