"""Each intent baseline learns: trained beats untrained on the same held-out windows."""

import numpy as np
import pytest

from idagc_bench.baselines import ALL_BASELINES, ConstantVelocityBaseline
from idagc_bench.intent_data import intent_windows
from idagc_bench.intent_metrics import error_summary

RATE, T_OBS, T_FUT = 100.0, 20, 30


def _windows(n, seed):
    """Damped oscillations pulled by a force: the force explains where the motion turns."""
    rng = np.random.default_rng(seed)
    t = np.arange(T_OBS + T_FUT) / RATE
    freq = rng.uniform(0.5, 1.5, (n, 1, 1))
    phase = rng.uniform(0, 2 * np.pi, (n, 1, 3))
    amp = rng.uniform(0.05, 0.15, (n, 1, 3))
    pos = amp * np.sin(2 * np.pi * freq * t[None, :, None] + phase)
    vel = np.gradient(pos, 1 / RATE, axis=1)
    force = -50.0 * pos  # spring-like pull toward the origin
    track = np.concatenate([pos, vel], -1).astype(np.float32)
    X = np.concatenate([track[:, :T_OBS], force[:, :T_OBS], np.zeros_like(force[:, :T_OBS])], -1)
    return X.astype(np.float32), track[:, T_OBS:]


@pytest.mark.parametrize("name", [n for n in ALL_BASELINES if n != "constant_velocity"])
def test_trained_beats_untrained(name):
    X, Y = _windows(256, seed=0)
    Xt, Yt = _windows(64, seed=1)
    cls = ALL_BASELINES[name]
    untrained = cls(horizon=T_FUT, hidden=32, epochs=0, batch_size=32).fit(X, Y)
    trained = cls(horizon=T_FUT, hidden=32, epochs=40, batch_size=32).fit(X, Y)
    e0 = error_summary(untrained.predict(Xt), Yt)["e_avg_mm"]
    e1 = error_summary(trained.predict(Xt), Yt)["e_avg_mm"]
    assert trained.predict(Xt).shape == Yt.shape
    assert e1 < 0.75 * e0, (name, e0, e1)


def test_training_stops_once_the_validation_loss_stalls_and_keeps_its_best_weights():
    import torch

    X, Y = _windows(40, seed=0)  # few windows: a long fit overfits, so the validation loss turns
    model = ALL_BASELINES["lstm"](horizon=T_FUT, hidden=32, epochs=300, batch_size=8, patience=3).fit(X, Y)
    assert model.epochs_run < 300 and len(model.validation_losses) == model.epochs_run
    assert np.argmin(model.validation_losses) == model.epochs_run - 1 - 3  # the last 3 epochs never improved
    inputs, targets, weights = model._training_data(X, Y[:, :T_FUT], np.ones(Y.shape[:2], np.float32))
    tail = slice(len(X) - 4, None)  # VALIDATION_FRACTION of 40 rows
    with torch.no_grad():
        kept = float(model._loss(torch.from_numpy(model.x_norm(inputs[tail])), torch.from_numpy(model.y_norm(targets[tail])),
                                 torch.from_numpy(weights[tail])))
    assert kept == pytest.approx(min(model.validation_losses), rel=1e-5)  # the best epoch's weights are the ones kept


def test_constant_velocity_is_exact_on_straight_lines():
    t = (np.arange(T_OBS + T_FUT) - T_OBS + 1) / RATE
    v = np.array([0.1, -0.2, 0.05])
    pos = t[:, None] * v[None]
    track = np.concatenate([pos, np.broadcast_to(v, pos.shape)], -1)[None].astype(np.float32)
    pred = ConstantVelocityBaseline(RATE, T_FUT).predict(track[:, :T_OBS])
    np.testing.assert_allclose(pred, track[:, T_OBS:], atol=1e-6)


def test_bayesian_samples_differ_and_predict_before_fit_fails():
    X, Y = _windows(64, seed=0)
    model = ALL_BASELINES["bayesian_mlp"](horizon=T_FUT, hidden=32, epochs=2).fit(X, Y)
    s = model.sample(X[:4], k=5)
    assert s.shape == (5, 4, T_FUT, 6) and np.std(s, axis=0).mean() > 0
    with pytest.raises(RuntimeError, match="before fit"):
        ALL_BASELINES["lstm"](horizon=T_FUT).predict(X)


def test_intent_windows_select_by_mode_and_turn_the_force_into_the_base_frame():
    human, force = (np.full((2, 4, 6), v, np.float32) for v in (2.0, 3.0))
    tool_down = np.zeros((2, 3), np.float32)  # the data contract's zero rotation: tool z along base -z
    X = intent_windows(human, force, np.array([2, 1]), tool_down)
    assert X.shape == (2, 4, 12)
    assert (X[0, :, :6] == 2).all() and np.allclose(X[0, :, 6:], [3, -3, -3, 3, -3, -3])
    assert (X[1, :, :6] == 2).all() and (X[1, :, 6:] == 0).all()
    yawed = intent_windows(human, force, np.array([2, 2]), np.array([[0, 0, np.pi / 2]] * 2, np.float32))
    assert np.allclose(yawed[0, :, 6:9], [3, 3, -3], atol=1e-5)  # sensor x, y turned 90 deg about base z
