"""Table II in the simulator: every intent predictor on the same split, sliced the same ways.

A predictor has `fit(X, Y, mask)` and `predict(X) -> (N, T_fut, 6)`, and may
have `sample(X, k) -> (K, N, T_fut, 6)` (then minADE_K is reported). One that
needs whole frames (the policy's HIE) has `predict_frames(IntentSet)` and
`sample_frames(IntentSet, k)` instead. Slices:
all test frames, the frames within 1 s after an intent change, each human
profile; the caller runs it again with a held-out profile for generalisation.
"""

from __future__ import annotations

import numpy as np
from tqdm.auto import tqdm

from ..metrics import intent_metrics
from .intent_data import IntentSet

RATE_HZ = 100.0
MIN_ADE_SAMPLES = 20


def slices(test: IntentSet) -> dict[str, np.ndarray]:
    out = {"all": np.ones(len(test), bool), "after intent change": test.after_change}
    for profile in sorted(set(test.profile) - {""}):
        out[f"profile {profile}"] = test.profile == profile
    return {name: keep for name, keep in out.items() if keep.any()}


def evaluate(predictors: dict, train: IntentSet, test: IntentSet, progress: bool = True) -> list[dict]:
    """One row per (method, slice): the metrics of intent_metrics plus the frame count."""
    rows = []
    groups = slices(test)
    for name, predictor in tqdm(predictors.items(), desc="intent predictors", disable=not progress):
        predictor.fit(train.X, train.Y, train.mask)
        pred, samples = predict(predictor, test)
        for group, keep in groups.items():
            metrics = intent_metrics(pred[keep], test.Y[keep], RATE_HZ, test.mask[keep],
                                     None if samples is None else samples[:, keep])
            rows.append({"method": name, "slice": group, "frames": int(keep.sum()), **metrics})
    return rows


def predict(predictor, data: IntentSet, n_samples: int = MIN_ADE_SAMPLES):
    """(point prediction (N, T, 6), samples (K, N, T, 6) or None) of a fitted predictor."""
    if hasattr(predictor, "predict_frames"):
        return predictor.predict_frames(data), predictor.sample_frames(data, n_samples)
    samples = predictor.sample(data.X, n_samples) if hasattr(predictor, "sample") else None
    return predictor.predict(data.X), samples


def ratio_to_best_baseline(rows: list[dict], method: str, metric: str = "e_avg_mm") -> dict[str, float]:
    """{slice: method's metric / the best other method's} (the paper's 0.26 / 1.94 is 0.13)."""
    out = {}
    for group in {r["slice"] for r in rows}:
        mine = [r[metric] for r in rows if r["slice"] == group and r["method"] == method]
        others = [r[metric] for r in rows if r["slice"] == group and r["method"] != method]
        if mine and others:
            out[group] = mine[0] / min(others)
    return out
