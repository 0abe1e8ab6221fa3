"""Physical-interaction quality metrics of the IDAGC paper (its Fig. 5), stroke tracking, mode-switch latency.

The pHRI functions take per-sample histories at a fixed rate (the env's 100 Hz `info["f_h_ticks"]`,
`f_r_ticks`, `ee_pos_ticks`, concatenated over the steps of interest): ``f_h`` the force the human
applies to the end effector, ``f_r`` the force the robot (its controller) applies there, both (T, 3)
in N, and ``x`` the end-effector position (T, 3) in m.

The noise floor ``min_force`` (0.5 N, about the F/T sensor's noise) decides what counts:

* a sample where |f_h| is below it is not interaction (nobody pushes): left out of every figure;
* where the human pushes and the robot's force is below it, the robot is not helping: such a sample
  counts against mu (not assisting) and has I_ASST ~ 0, but has no angle (theta is NaN there).
"""

from __future__ import annotations

import numpy as np

MIN_FORCE_N = 0.5
CONTROL_DT = 0.01  # s, the controller's (and the tick histories') sample period


def _as_vectors(*arrays: np.ndarray) -> list[np.ndarray]:
    out = [np.asarray(a, dtype=np.float64) for a in arrays]
    for a in out:
        if a.ndim != 2 or a.shape[1] != 3:
            raise ValueError(f"expected force/position arrays of shape (T, 3), got {a.shape}")
        if a.shape[0] != out[0].shape[0]:
            raise ValueError(f"arrays differ in length: {[b.shape[0] for b in out]}")
    return out


def interaction_mask(f_h: np.ndarray, min_force: float = MIN_FORCE_N) -> np.ndarray:
    """Samples that are interaction: the human's force reaches the noise floor."""
    (f_h,) = _as_vectors(f_h)
    return np.linalg.norm(f_h, axis=1) >= min_force


def interaction_angle(f_r: np.ndarray, f_h: np.ndarray, min_force: float = MIN_FORCE_N) -> np.ndarray:
    """theta_t = arccos(f_r.f_h / (|f_r| |f_h|)) in degrees, NaN where either |f| < min_force."""
    f_r, f_h = _as_vectors(f_r, f_h)
    n_r, n_h = np.linalg.norm(f_r, axis=1), np.linalg.norm(f_h, axis=1)
    valid = (n_r >= min_force) & (n_h >= min_force)
    cos = np.full(len(f_r), np.nan)
    cos[valid] = np.einsum("ij,ij->i", f_r[valid], f_h[valid]) / (n_r[valid] * n_h[valid])
    # Rounding can push |cos| a hair past 1 for parallel forces.
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def assistance_level(f_r: np.ndarray, f_h: np.ndarray, min_force: float = MIN_FORCE_N) -> np.ndarray:
    """I_ASST_t = f_r.f_h / |f_h| in N (projection of f_r on f_h), NaN where |f_h| < min_force."""
    f_r, f_h = _as_vectors(f_r, f_h)
    n_h = np.linalg.norm(f_h, axis=1)
    valid = n_h >= min_force
    out = np.full(len(f_r), np.nan)
    out[valid] = np.einsum("ij,ij->i", f_r[valid], f_h[valid]) / n_h[valid]
    return out


def assistance_share(f_r: np.ndarray, f_h: np.ndarray, min_force: float = MIN_FORCE_N) -> float:
    """mu = T(theta < 90 deg) / T over the interaction samples; NaN when there is no interaction.

    A sample where the human pushes but the robot's force is below the floor is in T and not in the
    numerator: a robot that goes limp does not assist.
    """
    interaction = interaction_mask(f_h, min_force)
    if not interaction.any():
        return float("nan")
    theta = interaction_angle(f_r, f_h, min_force)
    assisting = np.zeros(len(theta), dtype=bool)
    defined = ~np.isnan(theta)
    assisting[defined] = theta[defined] < 90.0
    return float(assisting[interaction].mean())


def human_work(f_h: np.ndarray, x: np.ndarray) -> float:
    """W = integral of f_h . dx in J (trapezoidal rule over consecutive samples).

    Signed: positive when the human pushes the arm the way it moves (the human spends energy), negative
    when the arm drags the human along. Not an effort figure on its own: see `human_positive_work`.
    """
    f_h, x = _as_vectors(f_h, x)
    if len(x) < 2:
        return 0.0
    f_mid = 0.5 * (f_h[1:] + f_h[:-1])
    return float(np.einsum("ij,ij->", f_mid, np.diff(x, axis=0)))


def human_positive_work(f_h: np.ndarray, x: np.ndarray | None = None, v: np.ndarray | None = None,
                        dt: float = CONTROL_DT) -> float:
    """W+ = integral of max(f_h . v, 0) dt in J: the energy the human spends, never refunded.

    From velocities `v` (T, 3) sampled every `dt` s (rectangle rule), or from positions `x`: then each
    interval's power is f_mid . dx / dt, and dt cancels. A robot that drags the human along earns no
    credit here (in the signed W it would, and could look better than one that needs no push at all).
    """
    if (x is None) == (v is None):
        raise ValueError("give exactly one of x (positions) or v (velocities)")
    if dt <= 0:
        raise ValueError(f"dt is the sample period in s and must be positive, got {dt}")
    if v is not None:
        f_h, v = _as_vectors(f_h, v)
        return float(np.maximum(np.einsum("ij,ij->i", f_h, v), 0.0).sum() * dt)
    f_h, x = _as_vectors(f_h, x)
    if len(x) < 2:
        return 0.0
    f_mid = 0.5 * (f_h[1:] + f_h[:-1])
    return float(np.maximum(np.einsum("ij,ij->i", f_mid, np.diff(x, axis=0)), 0.0).sum())


def phri_summary(f_h: np.ndarray, f_r: np.ndarray, x: np.ndarray, min_force: float = MIN_FORCE_N,
                 dt: float = CONTROL_DT) -> dict:
    """The paper's figures for one interaction: mean theta (deg), mean I_ASST (N), mu, W and W+ (J).

    theta and I_ASST are averaged where they are defined; `valid_samples` counts the interaction samples
    (mu's T) and `interaction_s` their duration at the sample period `dt`.
    """
    f_h, f_r, x = _as_vectors(f_h, f_r, x)
    theta = interaction_angle(f_r, f_h, min_force)
    i_asst = assistance_level(f_r, f_h, min_force)
    interaction = interaction_mask(f_h, min_force)
    return {
        "theta_deg": float(np.nanmean(theta)) if (~np.isnan(theta)).any() else float("nan"),
        "i_asst_n": float(np.nanmean(i_asst)) if interaction.any() else float("nan"),
        "mu": assistance_share(f_r, f_h, min_force),
        "w_j": human_work(f_h, x),
        "w_pos_j": human_positive_work(f_h, x=x, dt=dt),
        "valid_samples": int(interaction.sum()),
        "interaction_s": float(interaction.sum() * dt),
    }


# ---------------------------------------------------------------- writing
def distance_to_path(points: np.ndarray, strokes: list[np.ndarray]) -> np.ndarray:
    """Each point's distance (m) to the nearest point of the strokes ((n_i, 3) polylines)."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    starts = np.concatenate([np.asarray(s, dtype=np.float64)[:-1] for s in strokes])
    ends = np.concatenate([np.asarray(s, dtype=np.float64)[1:] for s in strokes])
    if len(starts) == 0:
        raise ValueError("the path needs at least one stroke of two points")
    edge = ends - starts  # (E, 3)
    rel = points[:, None, :] - starts[None, :, :]  # (P, E, 3)
    length2 = np.maximum(np.einsum("ej,ej->e", edge, edge), 1e-18)
    along = np.clip(np.einsum("pej,ej->pe", rel, edge) / length2, 0.0, 1.0)
    nearest = starts[None] + along[..., None] * edge[None]
    return np.linalg.norm(points[:, None, :] - nearest, axis=2).min(axis=1)


def stroke_tracking_error(tip: np.ndarray, strokes: list[np.ndarray]) -> float:
    """Mean distance (m) of the pen-tip samples (T, 3) from the stroke path; NaN without samples."""
    tip = np.asarray(tip, dtype=np.float64).reshape(-1, 3)
    return float(distance_to_path(tip, strokes).mean()) if len(tip) else float("nan")


def stroke_coverage_gap(tip: np.ndarray, strokes: list[np.ndarray], spacing: float = 0.002) -> float:
    """The largest distance (m) from a point of the path to the nearest pen-tip sample: small only when
    the pen went the whole way (a pen parked on one stroke tracks it well but leaves this large)."""
    tip = np.asarray(tip, dtype=np.float64).reshape(-1, 3)
    if not len(tip):
        return float("inf")
    samples = []
    for stroke in strokes:
        stroke = np.asarray(stroke, dtype=np.float64)
        for a, b in zip(stroke[:-1], stroke[1:], strict=True):
            n = max(int(np.ceil(np.linalg.norm(b - a) / spacing)), 1)
            samples.append(a + np.linspace(0.0, 1.0, n + 1)[:, None] * (b - a))
    path = np.concatenate(samples)
    gaps = np.linalg.norm(path[:, None, :] - tip[None, :, :], axis=2).min(axis=1)
    return float(gaps.max())


# ---------------------------------------------------------------- modes
def mode_switch_latency(true_modes, predicted_modes) -> np.ndarray:
    """Steps from each switch of the true per-step mode to the prediction's switch into the same mode.

    For a true switch at step s into mode m (the next true switch at s'): the first step in [s, s') where
    the prediction is m, minus s; if the prediction already is m at s - 1, the start of that run of m
    (not before the previous true switch), minus s, which is negative (an early switch). NaN where the
    prediction never reaches m before s' (a missed switch). One entry per true switch, in order.
    """
    true_modes, predicted_modes = np.asarray(true_modes), np.asarray(predicted_modes)
    if true_modes.ndim != 1 or true_modes.shape != predicted_modes.shape:
        raise ValueError(f"expected two per-step mode sequences of one length, got shapes "
                         f"{true_modes.shape} and {predicted_modes.shape}")
    switches = np.flatnonzero(true_modes[1:] != true_modes[:-1]) + 1
    bounds = [0, *switches.tolist(), len(true_modes)]
    latencies = []
    for k, s in enumerate(switches, start=1):
        previous, following, mode = bounds[k - 1], bounds[k + 1], true_modes[s]
        if predicted_modes[s - 1] == mode:
            start = s - 1
            while start > previous and predicted_modes[start - 1] == mode:
                start -= 1
            latencies.append(float(start - s))
            continue
        hits = np.flatnonzero(predicted_modes[s:following] == mode)
        latencies.append(float(hits[0]) if len(hits) else float("nan"))
    return np.array(latencies, dtype=np.float64)
