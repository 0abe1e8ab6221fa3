"""Table II in the simulator: every intent predictor on the same split, sliced the same ways.

A predictor has `fit(X, Y, mask)` and `predict(X) -> (N, T_fut, 6)`, and may
have `sample(X, k) -> (K, N, T_fut, 6)` (then minADE_K is reported). One that
needs whole frames (the policy's HIE) has `predict_frames(IntentSet)` and
`sample_frames(IntentSet, k)` instead, and one that trains on whole frames (the
privileged oracle, which reads the human's plan) `fit_frames(IntentSet)`. Slices: all test frames, the frames
within 1 s after an intent change, each human profile, and apart from these
the episodes of a profile held out of training (generalisation to a new human).
"""

from __future__ import annotations

import numpy as np
from tqdm.auto import tqdm

from .intent_metrics import intent_metrics
from .intent_data import IntentSet

RATE_HZ = 100.0
MIN_ADE_SAMPLES = 20


def held_out_slice(profile: str) -> str:
    return f"held-out profile {profile}"


def slices(test: IntentSet, held_out_profile: str | None = None) -> dict[str, np.ndarray]:
    """{slice: frame mask}; the in-distribution slices leave out the held-out profile's frames."""
    held = test.profile == held_out_profile if held_out_profile else np.zeros(len(test), bool)
    seen = ~held
    out = {"all": seen, "after intent change": seen & test.after_change}
    for profile in sorted(set(test.profile[seen]) - {""}):
        out[f"profile {profile}"] = test.profile == profile
    if held_out_profile:
        out[held_out_slice(held_out_profile)] = held
    return {name: keep for name, keep in out.items() if keep.any()}


def evaluate(predictors: dict, train: IntentSet, test: IntentSet, held_out_profile: str | None = None,
             progress: bool = True) -> list[dict]:
    """One row per (method, slice): the metrics of intent_metrics plus the frame count."""
    if held_out_profile and held_out_profile in set(train.profile):
        raise ValueError(f"the held-out profile {held_out_profile!r} is in the training frames")
    rows = []
    groups = slices(test, held_out_profile)
    for name, predictor in tqdm(predictors.items(), desc="intent predictors", disable=not progress):
        fit(predictor, train)
        pred, samples = predict(predictor, test)
        for group, keep in groups.items():
            metrics = intent_metrics(pred[keep], test.Y[keep], RATE_HZ, test.mask[keep],
                                     None if samples is None else samples[:, keep])
            rows.append({"method": name, "slice": group, "frames": int(keep.sum()), **metrics})
    return rows


def fit(predictor, data: IntentSet, horizon: int | None = None):
    """Train on `data`: whole frames where the predictor reads them (the oracle), else X -> the first
    `horizon` steps of Y (all of them for None)."""
    if hasattr(predictor, "fit_frames"):
        return predictor.fit_frames(data)
    return predictor.fit(data.X, data.Y[:, :horizon], data.mask[:, :horizon])


def predict(predictor, data: IntentSet, n_samples: int = MIN_ADE_SAMPLES):
    """(point prediction (N, T, 6), samples (K, N, T, 6) or None) of a fitted predictor."""
    if hasattr(predictor, "predict_frames"):
        return predictor.predict_frames(data), predictor.sample_frames(data, n_samples)
    samples = predictor.sample(data.X, n_samples) if hasattr(predictor, "sample") else None
    return predictor.predict(data.X), samples


def ratio_to_best_baseline(rows: list[dict], method: str, metric: str = "e_avg_mm",
                           baselines: list[str] | None = None, group_key: str = "slice") -> dict[str, float]:
    """{group (a slice, or the paper table's horizon): method's metric / the best baseline's} (the paper's
    0.26 / 1.94 is 0.13); the baselines are `baselines`, or every other method."""
    out = {}
    for group in dict.fromkeys(r[group_key] for r in rows):
        mine = [r[metric] for r in rows if r[group_key] == group and r["method"] == method]
        others = [r[metric] for r in rows if r[group_key] == group and r["method"] != method
                  and (baselines is None or r["method"] in baselines)]
        if mine and others:
            out[group] = mine[0] / min(others)
    return out
