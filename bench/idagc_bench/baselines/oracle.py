"""A privileged bound on intent prediction: the scripted human's own plan (simulator only, never a baseline).

The recorder stores, per frame, where the scripted human means its hand (the handle, when coupled) to be over
the next second (`privileged.human_plan`, rows 10 ms .. 1 s ahead, base frame). No predictor can know it, so
what it reaches bounds intent estimation in this simulator: the report says how much of the gap between the
best baseline and this bound a method closes. Like the HIE it reads whole frames (`fit_frames`,
`predict_frames`), since the plan is not in the history window X.
"""

from __future__ import annotations

import numpy as np

from ..frame_table import episode_split
from ..intent_data import PLAN_KEY, IntentSet
from ..intent_metrics import error_summary

ORACLE_NAME = "oracle (human's plan, privileged)"
RATE_HZ = 100.0
MODE_NAMES = {0: "autonomous", 1: "remote cooperation", 2: "physical interaction"}
RIDGE = 1e-2  # on standardised features: a few features, hundreds of rows, barely needed


def skip_reason(data: IntentSet) -> str | None:
    """Why no oracle can be scored on `data`, or None when it can."""
    if data.plan is None:
        return (f"the dataset has no `{PLAN_KEY}` column (recorded before the recorder stored the scripted "
                f"human's plan): record it again to get the bound")
    return None


def _features(X: np.ndarray, plan: np.ndarray) -> np.ndarray:
    """(N, 3, 4) per axis: the handle's offset from the plan now, its velocity, the plan's velocity, the force."""
    offset = X[:, -1, :3] - plan[:, 0]
    plan_velocity = (plan[:, 1] - plan[:, 0]) * RATE_HZ
    return np.stack([offset, X[:, -1, 3:6], plan_velocity, X[:, -1, 6:9]], axis=-1)


class PlanOracle:
    """Per mode, the plan or the plan plus a learned lag correction, whichever is better on validation episodes.

    Where the hand is free (remote cooperation, autonomous) it follows its plan exactly, so the plan is the
    natural oracle; its error there is the redirects the human has not made yet, which no correction can know.
    In physical interaction the handle lags the plan through the human-robot coupling, an error the plan alone
    keeps: a ridge regression per future step, shared by the three axes, on the handle's offset from the plan,
    its velocity, the plan's velocity and the force learns that lag. Linear on four features rather than a
    network: on the physical frames of 6 episodes held out of a 24-episode recording, the plan scored 8.0 mm
    e_avg, a residual MLP on the whole window and the plan 7.4 (5.3 on its train frames: it overfit), this
    correction 6.6. A validation part of the train episodes decides per mode, so a correction that does not
    help is not kept.
    """

    def __init__(self, validation_fraction: float = 0.25, seed: int = 0):
        self.validation_fraction, self.seed = validation_fraction, seed
        self.weights: dict[int, tuple[np.ndarray, np.ndarray]] = {}  # mode -> (feature scale, (T, 4) weights)
        self.validation: dict[int, dict] = {}  # mode -> e_avg (mm) of the plan and the corrected plan, the choice

    def fit(self, X, Y, mask=None):
        raise TypeError("PlanOracle reads the plan of whole frames: use fit_frames(IntentSet)")

    def fit_frames(self, train: IntentSet) -> "PlanOracle":
        if train.plan is None:
            raise ValueError(skip_reason(train))
        self.weights, self.validation = {}, {}
        for mode in np.unique(train.mode).tolist():
            rows = train.subset(train.mode == mode)
            if len(np.unique(rows.episode)) < 2:  # nothing to validate a correction on: the plan as it is
                self.validation[mode] = {"kept": "plan", "why": "one train episode of this mode"}
                continue
            held = episode_split(rows.episode, self.validation_fraction, self.seed)
            fit, val = rows.subset(~held), rows.subset(held)
            plan_mm = error_summary(val.plan, val.Y, val.mask)["e_avg_mm"]
            corrected_mm = error_summary(self._correct(val, _ridge(fit)), val.Y, val.mask)["e_avg_mm"]
            better = corrected_mm < plan_mm
            self.validation[mode] = {"plan_mm": plan_mm, "corrected_mm": corrected_mm,
                                     "kept": "plan + lag correction" if better else "plan"}
            if better:
                self.weights[mode] = _ridge(rows)  # refit on every train frame of the mode
        return self

    @staticmethod
    def _correct(data: IntentSet, weights) -> np.ndarray:
        scale, w = weights
        residual = np.einsum("naf,tf->nta", _features(data.X, data.plan) / scale, w)
        return data.plan + residual

    def predict_frames(self, data: IntentSet) -> np.ndarray:
        """(N, T_fut, 6): positions from the (corrected) plan, velocities its finite differences."""
        if data.plan is None:
            raise ValueError(skip_reason(data))
        position = data.plan.astype(np.float64).copy()
        for mode, weights in self.weights.items():
            rows = data.mode == mode
            if rows.any():
                position[rows] = self._correct(data.subset(rows), weights)
        velocity = np.gradient(position, 1.0 / RATE_HZ, axis=1)
        return np.concatenate([position, velocity], axis=-1).astype(np.float32)

    def sample_frames(self, data: IntentSet, k: int):
        return None  # one plan: no distribution to sample

    def describe(self) -> str:
        """What it kept per mode, with the validation errors that decided it, for the report."""
        parts = []
        for mode, v in sorted(self.validation.items()):
            numbers = (f" (validation e_avg: plan {v['plan_mm']:.1f} mm, corrected {v['corrected_mm']:.1f} mm)"
                       if "plan_mm" in v else f" ({v['why']})")
            parts.append(f"{MODE_NAMES.get(mode, mode)}: {v['kept']}{numbers}")
        return "; ".join(parts)


def _ridge(data: IntentSet) -> tuple[np.ndarray, np.ndarray]:
    """(feature scale (4,), weights (T, 4)) of the residual truth - plan, per future step, masked steps left out."""
    features = _features(data.X, data.plan).reshape(-1, 4)  # rows: (frame, axis)
    scale = np.maximum(np.sqrt((features ** 2).mean(0)), 1e-9)
    F = features / scale
    residual = (data.Y[..., :3] - data.plan).transpose(0, 2, 1).reshape(-1, data.plan.shape[1])  # (rows, T)
    weight = np.repeat(data.mask, 3, axis=0)  # (rows, T), the axes of a frame share its mask
    A = np.einsum("rf,rt,rg->tfg", F, weight, F) + RIDGE * len(F) * np.eye(4)
    b = np.einsum("rf,rt,rt->tf", F, weight, residual)
    return scale, np.linalg.solve(A, b[..., None])[..., 0]
