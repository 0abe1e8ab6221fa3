"""pHRI, stroke-tracking and mode-switch metrics on hand-made histories with known answers."""

import numpy as np
import pytest

from lerobot_env_ur5hrc.metrics import (
    assistance_level,
    assistance_share,
    distance_to_path,
    human_positive_work,
    human_work,
    interaction_angle,
    mode_switch_latency,
    phri_summary,
    stroke_coverage_gap,
    stroke_tracking_error,
)

X = np.array([1.0, 0.0, 0.0])
Y = np.array([0.0, 1.0, 0.0])


def _repeat(v, n=5):
    return np.tile(v, (n, 1))


def _line_x(n, length):
    x = np.zeros((n, 3))
    x[:, 0] = np.linspace(0.0, length, n)
    return x


@pytest.mark.parametrize(
    "f_r, expected_deg",
    [(2.0 * X, 0.0), (3.0 * Y, 90.0), (-4.0 * X, 180.0), (X + Y, 45.0)],
)
def test_angle_known_cases(f_r, expected_deg):
    theta = interaction_angle(_repeat(f_r), _repeat(5.0 * X))
    np.testing.assert_allclose(theta, expected_deg, atol=1e-9)


def test_angle_is_undefined_where_either_force_is_below_the_floor():
    f_h = np.array([5 * X, 5 * X, 0.1 * X, 5 * X])
    f_r = np.array([5 * X, -5 * X, 5 * X, 0.2 * Y])
    theta = interaction_angle(f_r, f_h)
    assert np.isnan(theta[2]) and np.isnan(theta[3])
    np.testing.assert_allclose(theta[:2], [0.0, 180.0], atol=1e-9)


def test_mu_leaves_out_no_push_and_counts_a_limp_robot_as_not_assisting():
    # Assisting, opposing, nobody pushing (not interaction), the human pushing against a limp robot.
    f_h = np.array([5 * X, 5 * X, 0.1 * X, 5 * X])
    f_r = np.array([5 * X, -5 * X, 5 * X, 0.2 * Y])
    assert assistance_share(f_r, f_h) == pytest.approx(1 / 3)
    # Only a limp robot: the human pushes the whole time and is never helped.
    assert assistance_share(np.zeros((4, 3)), _repeat(5 * X, 4)) == 0.0
    # Nobody pushes at all: no interaction, mu is undefined (not 0, not 1).
    assert np.isnan(assistance_share(_repeat(5 * X, 4), np.zeros((4, 3))))


def test_parallel_forces_do_not_produce_nan_from_rounding():
    v = np.array([0.1, 0.2, 0.3]) * 37.0
    assert interaction_angle(_repeat(v), _repeat(v * 3.0))[0] == pytest.approx(0.0, abs=1e-6)


def test_assistance_level_is_projection_on_human_force():
    f_h = _repeat(10.0 * X)
    f_r = _repeat(3.0 * X + 7.0 * Y)
    np.testing.assert_allclose(assistance_level(f_r, f_h), 3.0)
    np.testing.assert_allclose(assistance_level(-f_r, f_h), -3.0)
    assert np.isnan(assistance_level(f_r, np.zeros((5, 3)))).all()


def test_work_of_a_straight_push():
    # 10 N along x while the arm moves 0.3 m along x: 3 J; the y component does no work.
    n = 31
    x = _line_x(n, 0.3)
    f_h = _repeat(10.0 * X + 4.0 * Y, n)
    assert human_work(f_h, x) == pytest.approx(3.0)
    assert human_work(-f_h, x) == pytest.approx(-3.0)


def test_positive_work_never_refunds_and_a_negative_w_is_no_effort_win():
    # Out 0.2 m pushing 10 N along the motion (2 J spent), back 0.2 m dragged against 10 N (W -2 J).
    x = np.concatenate([_line_x(21, 0.2), _line_x(21, 0.2)[::-1][1:]])
    f_h = _repeat(10.0 * X, len(x))
    assert human_work(f_h, x) == pytest.approx(0.0, abs=1e-12)
    assert human_positive_work(f_h, x=x) == pytest.approx(2.0)
    # A robot that drags the human along all the way: W is negative, W+ says the human spent nothing.
    dragged = -f_h[:21]
    assert human_work(dragged, x[:21]) == pytest.approx(-2.0)
    assert human_positive_work(dragged, x=x[:21]) == 0.0


def test_positive_work_from_velocities_uses_the_sample_period():
    v = _repeat(0.5 * X, 100)  # 0.5 m/s for 100 samples
    f_h = _repeat(4.0 * X, 100)  # 2 W
    assert human_positive_work(f_h, v=v, dt=0.01) == pytest.approx(2.0)  # 1 s
    assert human_positive_work(f_h, v=v, dt=0.002) == pytest.approx(0.4)  # 0.2 s
    with pytest.raises(ValueError, match="exactly one"):
        human_positive_work(f_h)
    with pytest.raises(ValueError, match="positive"):
        human_positive_work(f_h, v=v, dt=0.0)


def test_summary_keys_and_values():
    n = 11
    x = _line_x(n, 0.1)
    s = phri_summary(_repeat(5.0 * X, n), _repeat(2.0 * X, n), x)
    assert {"theta_deg", "i_asst_n", "mu", "w_j", "w_pos_j", "valid_samples"} <= set(s)
    assert "work_j" not in s
    assert s["theta_deg"] == pytest.approx(0.0) and s["mu"] == 1.0
    assert s["i_asst_n"] == pytest.approx(2.0)
    assert s["w_j"] == pytest.approx(0.5) and s["w_pos_j"] == pytest.approx(0.5)
    assert s["valid_samples"] == n and s["interaction_s"] == pytest.approx(0.11)


def test_summary_with_a_limp_stretch_and_idle_samples():
    # 4 helped samples, 4 where the robot is limp, 2 where nobody pushes.
    f_h = np.concatenate([_repeat(5.0 * X, 8), np.zeros((2, 3))])
    f_r = np.concatenate([_repeat(3.0 * X, 4), np.zeros((6, 3))])
    s = phri_summary(f_h, f_r, np.zeros((10, 3)))
    assert s["valid_samples"] == 8 and s["mu"] == pytest.approx(0.5)
    assert s["theta_deg"] == pytest.approx(0.0)  # the angle exists only where the robot pushes
    assert s["i_asst_n"] == pytest.approx(1.5)  # (4 x 3 N + 4 x 0 N) / 8


def test_shape_errors():
    with pytest.raises(ValueError, match=r"\(T, 3\)"):
        interaction_angle(np.zeros((4, 2)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="length"):
        human_work(np.zeros((4, 3)), np.zeros((5, 3)))


# ---------------------------------------------------------------- strokes
L_SHAPE = [np.array([[0.0, 0.1, 0.0], [0.0, 0.0, 0.0], [0.05, 0.0, 0.0]])]


def test_distance_to_a_polyline():
    points = np.array([[0.0, 0.05, 0.0], [0.01, 0.05, 0.0], [0.08, 0.0, 0.0], [-0.03, -0.04, 0.0], [0.02, 0.0, 0.01]])
    np.testing.assert_allclose(distance_to_path(points, L_SHAPE), [0.0, 0.01, 0.03, 0.05, 0.01], atol=1e-12)


def test_tracking_error_and_coverage_gap():
    path = L_SHAPE[0]
    along = np.concatenate([np.linspace(path[0], path[1], 50), np.linspace(path[1], path[2], 25)])
    offset = along + np.array([0.0, 0.0, 0.004])  # the whole letter 4 mm over the path
    assert stroke_tracking_error(offset, L_SHAPE) == pytest.approx(0.004)
    assert stroke_coverage_gap(offset, L_SHAPE) == pytest.approx(0.004, abs=2e-3)
    # A pen that stops half way down the first stroke tracks perfectly but leaves the rest unwritten.
    half = along[:25]
    assert stroke_tracking_error(half, L_SHAPE) == pytest.approx(0.0, abs=1e-12)
    assert stroke_coverage_gap(half, L_SHAPE) == pytest.approx(np.hypot(0.05, 0.1 - 0.1 * 24 / 49), abs=1e-3)
    assert np.isnan(stroke_tracking_error(np.zeros((0, 3)), L_SHAPE))
    assert stroke_coverage_gap(np.zeros((0, 3)), L_SHAPE) == np.inf


# ---------------------------------------------------------------- modes
def test_mode_switch_latency_late_early_exact_and_missed():
    true = [0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 0, 0]
    pred = [0, 0, 0, 0, 0, 1, 2, 2, 2, 2, 2, 2]
    # 0->1 at 3: predicted 1 first at 5 (+2); 1->2 at 7: predicted 2 already from 6 (-1); 2->0 at 10: never.
    latency = mode_switch_latency(true, pred)
    assert latency[:2].tolist() == [2.0, -1.0] and np.isnan(latency[2])
    assert mode_switch_latency(true, true).tolist() == [0.0, 0.0, 0.0]


def test_an_early_switch_is_not_traced_back_past_the_previous_true_switch():
    true = [1, 1, 0, 0, 0, 2, 2]
    pred = [2, 2, 2, 2, 2, 2, 2]  # always 2: for the 0->2 switch at 5 the run reaches back to step 2
    assert mode_switch_latency(true, pred).tolist()[1] == -3.0
    with pytest.raises(ValueError, match="one length"):
        mode_switch_latency([0, 1], [0, 1, 1])
