"""Constant-velocity extrapolation: the reference every learned predictor must beat."""

import numpy as np


class ConstantVelocityBaseline:
    """x(t + k dt) = x(t) + k dt xdot(t); xdot held."""

    def __init__(self, rate_hz: float = 100.0, horizon: int = 100):
        self.dt, self.horizon = 1.0 / rate_hz, horizon

    def fit(self, X, Y, mask=None, **_):
        return self

    def predict(self, X) -> np.ndarray:
        X = np.asarray(X, dtype=np.float32)
        p0, v0 = X[:, -1, :3], X[:, -1, 3:6]
        k = (np.arange(self.horizon, dtype=np.float32) + 1.0) * self.dt
        pos = p0[:, None, :] + k[None, :, None] * v0[:, None, :]
        vel = np.broadcast_to(v0[:, None, :], pos.shape)
        return np.concatenate([pos, vel], axis=-1)
