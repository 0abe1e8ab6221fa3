"""Intent metrics on hand-made trajectories with known errors."""

import numpy as np
import pytest

from idagc_bench.intent_metrics import ade_fde, error_summary, intent_metrics, min_ade

RATE = 100.0


def _line(n_traj=2, steps=100, speed=1.0):
    """Straight lines along x at `speed` m/s, with velocity channels."""
    t = (np.arange(steps) + 1) / RATE
    traj = np.zeros((n_traj, steps, 6))
    traj[:, :, 0] = speed * t
    traj[:, :, 3] = speed
    return traj


def test_constant_offset_gives_that_error_everywhere():
    true = _line()
    pred = true.copy()
    pred[..., 1] += 0.002  # 2 mm sideways, velocities ignored
    pred[..., 4] += 10.0
    s = error_summary(pred, true)
    assert s["e_avg_mm"] == pytest.approx(2.0) and s["e_max_mm"] == pytest.approx(2.0)
    assert ade_fde(pred, true, 0.5, RATE) == pytest.approx((2.0, 2.0))


def test_error_growing_linearly_known_ade_fde():
    # The prediction stands still while the truth moves at 1 m/s: e[t] = 10 * (t + 1) mm.
    true = _line(n_traj=1)
    pred = np.zeros_like(true)
    ade, fde = ade_fde(pred, true, 0.1, RATE)
    assert ade == pytest.approx(np.mean(10.0 * np.arange(1, 11)))
    assert fde == pytest.approx(100.0)
    ade1, fde1 = ade_fde(pred, true, 1.0, RATE)
    assert fde1 == pytest.approx(1000.0) and ade1 == pytest.approx(505.0)
    assert error_summary(pred, true)["e_max_mm"] == pytest.approx(1000.0)


def test_mask_excludes_padding():
    true = _line(n_traj=2)
    pred = true.copy()
    pred[1, 50:, 0] += 1.0  # a huge error, but only where trajectory 1 is padding
    mask = np.ones((2, 100))
    mask[1, 50:] = 0
    s = error_summary(pred, true, mask)
    assert s["e_max_mm"] == pytest.approx(0.0)
    _, fde = ade_fde(pred, true, 1.0, RATE, mask)
    assert fde == pytest.approx(0.0)  # trajectory 1 drops out of the 1 s FDE


def test_min_ade_picks_the_best_sample_per_trajectory():
    true = _line(n_traj=2)
    good, bad = true.copy(), true.copy()
    bad[..., 2] += 0.01  # 10 mm off
    good[1, ..., 2] += 0.004  # trajectory 1's best is 4 mm off
    samples = np.stack([bad, good, bad])
    assert min_ade(samples, true, 1.0, RATE) == pytest.approx((0.0 + 4.0) / 2)


def test_all_metrics_and_bad_shapes():
    true = _line()
    m = intent_metrics(true, true, RATE, samples=np.stack([true, true]))
    assert set(m) >= {"e_avg_mm", "e_max_mm", "ade_0.1s_mm", "fde_1s_mm", "min_ade_0.5s_mm"}
    assert all(v == 0.0 for k, v in m.items() if k.endswith("_mm"))
    with pytest.raises(ValueError, match="does not match"):
        error_summary(true[:, :50], true)
    with pytest.raises(ValueError, match="horizon"):
        ade_fde(true, true, 2.0, RATE)
