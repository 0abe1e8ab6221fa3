"""Table II as the paper measures it: short horizons on the physical frames, and the online baseline adapts."""

import numpy as np
import pytest

from idagc_bench.baselines import ConstantVelocityBaseline
from idagc_bench.baselines.oracle import PlanOracle
from idagc_bench.baselines.online_mlp import OnlineMLPBaseline
from idagc_bench.intent_data import IntentSet
from idagc_bench.intent_eval import ratio_to_best_baseline
from idagc_bench.paper_protocol import HORIZONS, paper_rows, physical_frames

RATE, T_OBS, T_FUT = 100.0, 20, 100


def _set(n, velocity, seed, tasks=None, modes=None, frames_per_episode=5, plan=False):
    """Straight-line hand tracks at `velocity` (m/s, per axis), episodes of consecutive frames; `plan`: with
    the scripted human's plan column, here the true future."""
    rng = np.random.default_rng(seed)
    t = np.arange(-T_OBS + 1, T_FUT + 1) / RATE
    start = rng.normal(0, 0.1, (n, 1, 3))
    pos = start + velocity * t[None, :, None]
    vel = np.broadcast_to(velocity, pos.shape)
    track = np.concatenate([pos, vel], -1).astype(np.float32)
    X = np.concatenate([track[:, :T_OBS], np.zeros((n, T_OBS, 6), np.float32)], -1)
    return IntentSet(X=X, Y=track[:, T_OBS:], mask=np.ones((n, T_FUT), np.float32),
                     mode=np.full(n, 2) if modes is None else np.asarray(modes), episode=np.arange(n) // frames_per_episode,
                     index=np.arange(n), profile=np.full(n, "nominal"),
                     task=np.full(n, "PHRIObstacle-v0") if tasks is None else np.asarray(tasks),
                     after_change=np.zeros(n, bool), plan=track[:, T_OBS:, :3].copy() if plan else None)


def test_only_physical_phriobstacle_frames_are_scored():
    tasks = ["PHRIObstacle-v0", "GuidedPlace-v0", "PHRIObstacle-v0", "PHRIObstacle-v0"]
    data = _set(4, np.array([0.1, 0, 0]), 0, tasks=tasks, modes=[2, 2, 0, 2])
    assert physical_frames(data).index.tolist() == [0, 3]


def test_constant_velocity_is_exact_on_straight_lines_at_both_horizons():
    train, test = _set(20, np.array([0.1, -0.05, 0.02]), 0), _set(10, np.array([0.1, -0.05, 0.02]), 1)
    rows = paper_rows({"cv": ConstantVelocityBaseline(horizon=10)}, train, test)
    assert {r["horizon"] for r in rows} == set(HORIZONS)
    assert all(r["e_avg_mm"] < 1e-3 and r["frames"] == 10 for r in rows)
    rows += [{**r, "method": "twice", "e_avg_mm": 2 * r["e_avg_mm"] + 1} for r in rows]
    assert ratio_to_best_baseline(rows, "cv", baselines=["twice"], group_key="horizon") == pytest.approx(
        {h: next(r["e_avg_mm"] for r in rows if r["method"] == "cv" and r["horizon"] == h)
         / next(r["e_avg_mm"] for r in rows if r["method"] == "twice" and r["horizon"] == h) for h in HORIZONS})


def test_the_privileged_oracle_trains_on_whole_frames_and_reads_the_plan():
    """The bound row: fitted through fit_frames (it has no fit on X, Y) and exact where the hand keeps its plan,
    with constant velocity's error on curved tracks far above it."""
    train, test = _set(20, np.array([0.1, 0, 0]), 0, plan=True), _set(10, np.array([0.1, 0, 0]), 1, plan=True)
    bend = 0.5 * 2.0 * (np.arange(1, T_FUT + 1) / RATE) ** 2  # 2 m/s^2 along y, which no X shows
    for data in (train, test):
        data.Y[..., 1] += bend
        data.plan[..., 1] += bend
    rows = paper_rows({"cv": ConstantVelocityBaseline(horizon=10), "oracle": PlanOracle()}, train, test)
    error = {(r["method"], r["horizon"]): r["e_avg_mm"] for r in rows}
    assert max(error["oracle", h] for h in HORIZONS) < 1e-3
    assert error["cv", "0.1 s"] > 1.0  # 2 m/s^2 over 0.1 s: 10 mm at its end


def test_the_online_network_adapts_to_what_it_was_not_trained_on():
    """Trained on hands at rest, tested on hands moving: online steps on each seen future cut the error."""
    train, test = _set(200, np.zeros(3), 0), _set(40, np.array([0.3, 0.0, 0.0]), 1, frames_per_episode=40)
    offline = OnlineMLPBaseline(horizon=10, hidden=32, epochs=20, online_lr=0.0).fit(train.X, train.Y, train.mask)
    online = OnlineMLPBaseline(horizon=10, hidden=32, epochs=20, online_lr=0.02).fit(train.X, train.Y, train.mask)
    error = {name: np.abs(model.predict_frames(test)[..., :3] - test.Y[:, :10, :3]).mean()
             for name, model in (("offline", offline), ("online", online))}
    assert error["online"] < 0.8 * error["offline"], error
