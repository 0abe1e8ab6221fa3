"""Table II as the paper measures it: pHRI obstacle-avoidance frames, short horizons, position error.

The paper scores intent estimators on its pHRI obstacle-avoidance data at 100 Hz, split 80/20, over short
horizons only (its baselines predict short term): e_avg and e_max of the position, in mm. Here: the
PHRIObstacle frames in physical interaction of the report's split (80 % train, 20 % test episodes),
horizons of one sample (10 ms) and ten (0.1 s). Every method is gated by the true mode (the HIE's X holds
f_h there); the policy's HIE gated by its own mode head is an extra row, and the privileged oracle
shows how far knowing the scripted human's own plan gets at these horizons.
"""

from __future__ import annotations


from .intent_data import IntentSet
from .intent_eval import fit, predict
from .intent_metrics import position_errors_mm

TASK = "PHRIObstacle-v0"
MODE_PHYSICAL = 2
HORIZONS = {"10 ms": 1, "0.1 s": 10}  # name -> 100 Hz samples
SHORT_HORIZON = max(HORIZONS.values())  # what the baselines are trained to predict


def physical_frames(data: IntentSet, task: str = TASK) -> IntentSet:
    return data.subset((data.task == task) & (data.mode == MODE_PHYSICAL))


def paper_rows(predictors: dict, train: IntentSet, test: IntentSet) -> list[dict]:
    """One row per (method, horizon): e_avg, e_max (mm) over the test frames' valid future samples."""
    rows = []
    for name, predictor in predictors.items():
        fit(predictor, train, SHORT_HORIZON)
        prediction = predict(predictor, test)[0]
        for horizon, steps in HORIZONS.items():
            errors = position_errors_mm(prediction[:, :steps], test.Y[:, :steps])
            valid = test.mask[:, :steps] > 0
            rows.append({"method": name, "horizon": horizon, "frames": len(test),
                         "e_avg_mm": float(errors[valid].mean()), "e_max_mm": float(errors[valid].max())})
    return rows

