"""Intent-estimation baselines of the IDAGC paper's Table II, small and honest.

Every baseline sees what the HIE sees: a history window X (N, T_obs, C) whose
channels are [x (3), xdot (3), f (C - 6)] at 100 Hz, and predicts the future
Y (N, T_fut, 6) = [x, xdot] at 100 Hz. See `intent_data.intent_windows` for how X
is built from a dataset frame.
"""

from .bayesian_mlp import BayesianMLPBaseline
from .constant_velocity import ConstantVelocityBaseline
from .lstm import LSTMBaseline
from .mlp_rollout import MLPRolloutBaseline

ALL_BASELINES = {
    "constant_velocity": ConstantVelocityBaseline,
    "mlp_rollout": MLPRolloutBaseline,
    "lstm": LSTMBaseline,
    "bayesian_mlp": BayesianMLPBaseline,
}

__all__ = ["ALL_BASELINES", "BayesianMLPBaseline", "ConstantVelocityBaseline", "LSTMBaseline", "MLPRolloutBaseline"]
