"""Error against the time since an intent change, and when a predictor recovers."""

import numpy as np

from idagc_bench.intent_change import error_after_change, frame_errors, recovery_time_s


def test_errors_are_binned_by_the_time_since_the_change():
    errors = np.array([10.0, 8.0, 6.0, 99.0, 4.0])
    since = np.array([0.0, 0.1, 0.2, np.nan, 0.1])
    curve = error_after_change(errors, since)
    assert curve == [{"t_s": 0.0, "frames": 1, "error_mm": 10.0}, {"t_s": 0.1, "frames": 2, "error_mm": 6.0},
                     {"t_s": 0.2, "frames": 1, "error_mm": 6.0}]


def test_recovery_is_halfway_from_the_peak_to_the_settled_error():
    curve = [{"t_s": round(0.1 * k, 1), "error_mm": e} for k, e in enumerate([20, 40, 35, 28, 25, 21, 20])]
    assert recovery_time_s(curve) == 0.3  # 40 -> halfway to 20 is 30: first reached at 0.3 s
    assert np.isnan(recovery_time_s([{"t_s": 0.0, "error_mm": 1.0}]))


def test_frame_errors_average_the_next_half_second_of_valid_samples():
    true = np.zeros((2, 100, 6), np.float32)
    pred = true.copy()
    pred[:, :, 0] = 0.01  # 10 mm everywhere
    mask = np.ones((2, 100), np.float32)
    mask[1, 10:] = 0
    assert np.allclose(frame_errors(pred, true, mask), [10.0, 10.0])


def test_lead_is_how_much_sooner_than_the_kinematic_baseline_a_method_recovers():
    from idagc_bench.cli import _change_rows

    curve = [{"t_s": 0.0, "error_mm": 10.0}]
    rows = {r["method"]: r for r in _change_rows({"constant_velocity": {"curve": curve, "recovery_s": 0.5},
                                                  "IDAGC (HIE)": {"curve": curve, "recovery_s": 0.3}})}
    assert rows["IDAGC (HIE)"]["lead_ms"] == 200.0 and rows["constant_velocity"]["lead_ms"] == 0.0
    assert rows["IDAGC (HIE)"]["0.0 s"] == 10.0 and np.isnan(rows["IDAGC (HIE)"]["0.2 s"])
