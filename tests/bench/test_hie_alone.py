"""The HIE trained alone, as a Table II row: it learns, and starts as constant velocity."""

import numpy as np

from idagc_bench.baselines import ConstantVelocityBaseline
from idagc_bench.intent_metrics import error_summary
from idagc_bench.hie_alone import HIEAlone


def _turning_windows(n, seed, t_obs=20, t_fut=30, rate=100.0):
    """Circular hand motion: constant-velocity extrapolation misses every turn."""
    rng = np.random.default_rng(seed)
    t = np.arange(t_obs + t_fut) / rate
    omega, phase = rng.uniform(3.0, 6.0, (n, 1)), rng.uniform(0, 2 * np.pi, (n, 1))
    pos = 0.1 * np.stack([np.cos(omega * t + phase), np.sin(omega * t + phase), 0 * t + 0 * phase], -1)
    vel = np.gradient(pos, 1 / rate, axis=1)
    track = np.concatenate([pos, vel], -1).astype(np.float32)
    X = np.concatenate([track[:, :t_obs], np.zeros((n, t_obs, 6), np.float32)], -1)
    return X, track[:, t_obs:]


def test_hie_alone_starts_as_constant_velocity_and_learns_the_turns():
    X, Y = _turning_windows(256, seed=0)
    Xt, Yt = _turning_windows(64, seed=1)
    untrained = HIEAlone(horizon=30, dim=32, heads=2, latent_dim=8, epochs=0, batch_size=32).fit(X, Y)
    np.testing.assert_allclose(untrained.predict(Xt), ConstantVelocityBaseline(horizon=30).predict(Xt), atol=1e-5)
    trained = HIEAlone(horizon=30, dim=32, heads=2, latent_dim=8, epochs=30, batch_size=32).fit(X, Y)
    e_cv = error_summary(untrained.predict(Xt), Yt)["e_avg_mm"]
    e_hie = error_summary(trained.predict(Xt), Yt)["e_avg_mm"]
    assert e_hie < 0.75 * e_cv, (e_cv, e_hie)
    samples = trained.sample(Xt, 4)
    assert samples.shape == (4, *Yt.shape) and np.abs(samples[0] - samples[1]).max() > 0


def test_early_stopping_watches_the_point_prediction_not_the_elbo():
    """The ELBO never falls below the KL's free bits whatever the prediction does; what early stopping
    watches is the error of the prior mean's decoded future, which falls as the model learns the turns."""
    X, Y = _turning_windows(256, seed=0)
    model = HIEAlone(horizon=30, dim=32, heads=2, latent_dim=8, epochs=8, batch_size=32, kl_free_bits=2.0).fit(X, Y)
    losses = model.validation_losses
    assert min(losses) < model.kl_free_bits, losses
    assert min(losses[1:]) < losses[0], losses
