"""pHRI metrics on hand-made force histories with known answers."""

import numpy as np
import pytest

from lerobot_env_ur5hrc.metrics import (
    assistance_level,
    assistance_share,
    human_work,
    interaction_angle,
    phri_summary,
)

X = np.array([1.0, 0.0, 0.0])
Y = np.array([0.0, 1.0, 0.0])


def _repeat(v, n=5):
    return np.tile(v, (n, 1))


@pytest.mark.parametrize(
    "f_r, expected_deg",
    [(2.0 * X, 0.0), (3.0 * Y, 90.0), (-4.0 * X, 180.0), (X + Y, 45.0)],
)
def test_angle_known_cases(f_r, expected_deg):
    theta = interaction_angle(_repeat(f_r), _repeat(5.0 * X))
    np.testing.assert_allclose(theta, expected_deg, atol=1e-9)


def test_angle_masks_small_forces_and_share_ignores_them():
    f_h = np.array([5 * X, 5 * X, 0.1 * X, 5 * X])
    f_r = np.array([5 * X, -5 * X, 5 * X, 0.2 * Y])
    theta = interaction_angle(f_r, f_h)
    assert np.isnan(theta[2]) and np.isnan(theta[3])
    np.testing.assert_allclose(theta[:2], [0.0, 180.0], atol=1e-9)
    assert assistance_share(theta) == pytest.approx(0.5)
    assert np.isnan(assistance_share(np.full(3, np.nan)))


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
    x = np.zeros((n, 3))
    x[:, 0] = np.linspace(0.0, 0.3, n)
    f_h = _repeat(10.0 * X + 4.0 * Y, n)
    assert human_work(f_h, x) == pytest.approx(3.0)
    assert human_work(-f_h, x) == pytest.approx(-3.0)


def test_summary_and_shape_errors():
    n = 11
    x = np.zeros((n, 3))
    x[:, 0] = np.linspace(0, 0.1, n)
    s = phri_summary(_repeat(5.0 * X, n), _repeat(2.0 * X, n), x)
    assert s["theta_deg"] == pytest.approx(0.0) and s["mu"] == 1.0
    assert s["i_asst_n"] == pytest.approx(2.0) and s["work_j"] == pytest.approx(0.5)
    assert s["valid_samples"] == n
    with pytest.raises(ValueError, match=r"\(T, 3\)"):
        interaction_angle(np.zeros((4, 2)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="length"):
        human_work(np.zeros((4, 3)), np.zeros((5, 3)))
