"""Physical-interaction quality metrics of the IDAGC paper (its Fig. 5).

All functions take per-sample force histories sampled at a fixed rate:
``f_h`` the force the human applies to the end effector, ``f_r`` the force
the robot (its controller) applies at the end effector, both (T, 3) in N, and
``x`` the end-effector position (T, 3) in m.

Angles are only defined where both forces are large enough to have a
direction: samples where either norm is below ``min_force`` (0.5 N, about the
F/T sensor's noise floor) are masked out, so sensor noise at rest does not
count as disagreement.
"""

from __future__ import annotations

import numpy as np

MIN_FORCE_N = 0.5


def _as_forces(*arrays: np.ndarray) -> list[np.ndarray]:
    out = [np.asarray(a, dtype=np.float64) for a in arrays]
    for a in out:
        if a.ndim != 2 or a.shape[1] != 3:
            raise ValueError(f"expected force/position arrays of shape (T, 3), got {a.shape}")
        if a.shape[0] != out[0].shape[0]:
            raise ValueError(f"arrays differ in length: {[b.shape[0] for b in out]}")
    return out


def interaction_angle(f_r: np.ndarray, f_h: np.ndarray, min_force: float = MIN_FORCE_N) -> np.ndarray:
    """theta_t = arccos(f_r.f_h / (|f_r| |f_h|)) in degrees, NaN where either |f| < min_force."""
    f_r, f_h = _as_forces(f_r, f_h)
    n_r, n_h = np.linalg.norm(f_r, axis=1), np.linalg.norm(f_h, axis=1)
    valid = (n_r >= min_force) & (n_h >= min_force)
    cos = np.full(len(f_r), np.nan)
    cos[valid] = np.einsum("ij,ij->i", f_r[valid], f_h[valid]) / (n_r[valid] * n_h[valid])
    # Rounding can push |cos| a hair past 1 for parallel forces.
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def assistance_level(f_r: np.ndarray, f_h: np.ndarray, min_force: float = MIN_FORCE_N) -> np.ndarray:
    """I_ASST_t = f_r.f_h / |f_h| in N (projection of f_r on f_h), NaN where |f_h| < min_force."""
    f_r, f_h = _as_forces(f_r, f_h)
    n_h = np.linalg.norm(f_h, axis=1)
    valid = n_h >= min_force
    out = np.full(len(f_r), np.nan)
    out[valid] = np.einsum("ij,ij->i", f_r[valid], f_h[valid]) / n_h[valid]
    return out


def assistance_share(theta_deg: np.ndarray) -> float:
    """mu = share of valid (non-NaN) samples with theta < 90 deg; NaN when none is valid."""
    theta_deg = np.asarray(theta_deg, dtype=np.float64)
    valid = ~np.isnan(theta_deg)
    return float(np.mean(theta_deg[valid] < 90.0)) if valid.any() else float("nan")


def human_work(f_h: np.ndarray, x: np.ndarray) -> float:
    """W = integral of f_h . dx in J (trapezoidal rule over consecutive samples).

    Signed: positive when the human pushes the arm the way it moves (the human
    spends energy), negative when the arm drags the human along.
    """
    f_h, x = _as_forces(f_h, x)
    if len(x) < 2:
        return 0.0
    f_mid = 0.5 * (f_h[1:] + f_h[:-1])
    return float(np.einsum("ij,ij->", f_mid, np.diff(x, axis=0)))


def phri_summary(f_h: np.ndarray, f_r: np.ndarray, x: np.ndarray, min_force: float = MIN_FORCE_N) -> dict:
    """The paper's four numbers for one interaction: mean theta (deg), mean I_ASST (N), mu, W (J)."""
    theta = interaction_angle(f_r, f_h, min_force)
    i_asst = assistance_level(f_r, f_h, min_force)
    valid = ~np.isnan(theta)
    return {
        "theta_deg": float(np.mean(theta[valid])) if valid.any() else float("nan"),
        "i_asst_n": float(np.nanmean(i_asst)) if (~np.isnan(i_asst)).any() else float("nan"),
        "mu": assistance_share(theta),
        "work_j": human_work(f_h, x),
        "valid_samples": int(valid.sum()),
    }
