"""The privileged oracle (the scripted human's plan) and the share of the baseline-to-oracle headroom closed."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from idagc_bench.baselines import ConstantVelocityBaseline
from idagc_bench.baselines.oracle import ORACLE_NAME, PlanOracle, skip_reason
from idagc_bench.headroom import headroom_closed, headroom_table
from idagc_bench.intent_data import PLAN_KEY, IntentSet, load_intent_set
from idagc_bench.intent_eval import evaluate
from idagc_bench.intent_metrics import intent_metrics

BIN = Path(sys.executable).parent
MODE_REMOTE, MODE_PHYSICAL = 1, 2


@pytest.fixture(scope="module")
def plan_dataset(tmp_path_factory):
    """4 real episodes (PHRIObstacle, RemoteHandover alternating) recorded by the CLI, with the plan column."""
    root = tmp_path_factory.mktemp("oracle") / "data"
    result = subprocess.run(
        [str(BIN / "ur5hrc-record"), "--task", "PHRIObstacle-v0", "RemoteHandover-v0", "--episodes", "4",
         "--root", str(root), "--repo-id", "local/t", "--image-size", "32", "--no-video", "--seed", "0"],
        capture_output=True, text=True, timeout=300,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    return root


def test_the_plan_column_is_read_with_the_recorder_s_key(plan_dataset):
    from lerobot_env_ur5hrc.recording.features import PLAN_KEY as RECORDED_KEY

    data = load_intent_set(plan_dataset)
    assert PLAN_KEY == RECORDED_KEY and skip_reason(data) is None
    assert data.plan.shape == (len(data), data.Y.shape[1], 3)
    assert data.subset(data.mode == MODE_REMOTE).plan.shape[0] == int((data.mode == MODE_REMOTE).sum())


def test_oracle_is_far_below_constant_velocity_where_the_hand_follows_its_plan(plan_dataset):
    data = load_intent_set(plan_dataset)
    tasks = {int(e): t for e, t in zip(data.episode, data.task)}
    test_episode = max(e for e, t in tasks.items() if t == "RemoteHandover-v0")
    train = data.of_episodes([e for e in tasks if e != test_episode])
    test = data.of_episodes([test_episode])
    remote = test.subset(test.mode == MODE_REMOTE)
    assert len(remote) > 20
    oracle = PlanOracle().fit_frames(train)
    ade = {name: intent_metrics(pred, remote.Y, 100.0, remote.mask)["ade_1s_mm"]
           for name, pred in (("oracle", oracle.predict_frames(remote)),
                              ("constant velocity", ConstantVelocityBaseline().predict(remote.X)))}
    assert ade["oracle"] < 0.3 * ade["constant velocity"], ade
    rows = evaluate({"constant_velocity": ConstantVelocityBaseline(), ORACLE_NAME: PlanOracle()}, train, test,
                    progress=False)
    by = {(r["method"], r["slice"]): r for r in rows}
    assert by[(ORACLE_NAME, "all")]["ade_1s_mm"] < by[("constant_velocity", "all")]["ade_1s_mm"]
    assert "min_ade_1s_mm" not in by[(ORACLE_NAME, "all")]  # one plan, no samples


def test_the_oracle_is_never_one_of_the_report_s_baselines():
    from idagc_bench import cli

    rows = [{"method": m, "slice": "all"} for m in (cli.INTENT_ROW, cli.HIE_ALONE_ROW, ORACLE_NAME, "lstm")]
    assert cli._baselines(rows) == ["lstm"]


def _synthetic(n, mode, lag: bool, seed=0):
    """Frames whose plan moves straight; with `lag` the handle starts off the plan by d and closes it as
    exp(-t / 0.3 s), the coupling lag the correction is there to learn; without, the hand is on its plan."""
    rng = np.random.default_rng(seed)
    t = np.arange(1, 101) / 100.0
    start, velocity = rng.normal(0, 0.2, (n, 1, 3)), rng.normal(0, 0.3, (n, 1, 3))
    plan = (start + velocity * t[None, :, None]).astype(np.float32)
    offset = rng.normal(0, 0.02, (n, 3)) if lag else np.zeros((n, 3))
    truth = plan + (offset[:, None] * np.exp(-t / 0.3)[None, :, None] if lag else 0.0)
    X = np.zeros((n, 5, 12), np.float32)
    X[:, -1, :3] = plan[:, 0] + offset
    X[:, -1, 3:6] = velocity[:, 0]
    Y = np.concatenate([truth, np.zeros_like(truth)], axis=-1).astype(np.float32)
    return IntentSet(X=X, Y=Y, mask=np.ones((n, 100), np.float32), mode=np.full(n, mode), episode=np.arange(n) // 10,
                     index=np.arange(n), profile=np.array([""] * n), task=np.array([""] * n),
                     after_change=np.zeros(n, bool), plan=plan)


def test_the_lag_correction_is_kept_where_it_helps_and_the_plan_where_nothing_lags():
    physical, remote = _synthetic(200, MODE_PHYSICAL, lag=True), _synthetic(200, MODE_REMOTE, lag=False, seed=1)
    oracle = PlanOracle().fit_frames(physical)
    assert oracle.validation[MODE_PHYSICAL]["kept"] == "plan + lag correction"
    test = _synthetic(100, MODE_PHYSICAL, lag=True, seed=2)
    plan_mm = intent_metrics(test.plan, test.Y, 100.0)["e_avg_mm"]
    oracle_mm = intent_metrics(oracle.predict_frames(test), test.Y, 100.0)["e_avg_mm"]
    assert plan_mm > 3.0 and oracle_mm < 0.1 * plan_mm, (plan_mm, oracle_mm)
    oracle = PlanOracle().fit_frames(remote)
    assert oracle.validation[MODE_REMOTE]["kept"] == "plan" and not oracle.weights
    assert np.allclose(oracle.predict_frames(remote)[..., :3], remote.plan)
    assert "remote cooperation: plan" in oracle.describe()


def _rows(values: dict[str, float], slice_="all", metric="ade_1s_mm"):
    return [{"method": m, "slice": slice_, metric: v} for m, v in values.items()]


def test_headroom_closed_is_the_share_of_the_gap_from_the_best_baseline_to_the_oracle():
    base = {"cv": 10.0, "lstm": 8.0, "oracle": 2.0}
    for mine, share in ((5.0, 0.5), (8.0, 0.0), (2.0, 1.0), (11.0, -0.5), (1.4, 1.1)):
        value, why = headroom_closed(_rows({**base, "hie": mine}), "hie", ["cv", "lstm"], "oracle", "all")
        assert value == pytest.approx(share) and why is None
    table = headroom_table(_rows({**base, "hie": 5.0}), ["hie"], ["cv", "lstm"], "oracle", slices=("all",))
    assert table == {"hie": {"all": {"ratio": pytest.approx(5.0 / 8.0), "headroom_closed": pytest.approx(0.5),
                                     "why": None}}}


@pytest.mark.parametrize("oracle_value", [8.0, 9.0])
def test_no_headroom_gives_none_and_says_why(oracle_value):
    rows = _rows({"cv": 10.0, "lstm": 8.0, "oracle": oracle_value, "hie": 5.0})
    value, why = headroom_closed(rows, "hie", ["cv", "lstm"], "oracle", "all")
    assert value is None and "no headroom" in why and "lstm (8.00)" in why
    value, why = headroom_closed(rows, "hie", ["cv", "lstm"], "oracle", "after intent change")
    assert value is None and "on the slice 'after intent change'" in why


def test_a_dataset_without_the_plan_skips_the_oracle_with_its_reason(plan_dataset, tmp_path):
    from idagc_bench import cli

    old = tmp_path / "old"
    shutil.copytree(plan_dataset, old)
    info = json.loads((old / "meta" / "info.json").read_text())
    del info["features"][PLAN_KEY]  # as a dataset recorded before the recorder stored the plan
    (old / "meta" / "info.json").write_text(json.dumps(info))
    data = load_intent_set(old)
    reason = skip_reason(data)
    assert data.plan is None and PLAN_KEY in reason and "\n" not in reason
    with pytest.raises(ValueError, match="no `privileged.human_plan` column"):
        PlanOracle().fit_frames(data)

    metrics = {cli.INTENT_ROW: 4.0, cli.HIE_ALONE_ROW: 6.0, "constant_velocity": 10.0, "lstm": 8.0}
    intent = {"rows": _rows(metrics) + _rows(metrics, "after intent change"),
              "oracle": {"method": ORACLE_NAME, "skipped": reason, "kept": None}}
    intent["headroom"] = cli._headroom(intent)
    entry = intent["headroom"][cli.INTENT_ROW]["after intent change"]
    assert entry["ratio"] == pytest.approx(0.5) and entry["headroom_closed"] is None and reason in entry["why"]
    section = cli._headroom_section(intent)
    assert section.splitlines()[0] == f"Oracle skipped: {reason}."
    assert f"{cli.INTENT_ROW} not checked" in section
