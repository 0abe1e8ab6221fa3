"""The writing task's report (Figs. 7-8): the controllers in the writing phase only, in the real simulator, and
the mode-switch latency."""

import json

import gymnasium as gym
import numpy as np
import pytest

import lerobot_env_ur5hrc  # noqa: F401  (registers the gym ids)
from idagc_bench.phri_controllers import AdmittanceController, RoleSwitchingController
from idagc_bench.phri_eval import ExpertController, markdown_table, rollout
from idagc_bench.writing_eval import (GYM_ID, PHRI_KEYS, TABLE_COLUMNS, WritingPhaseOnly, run_writing_comparison,
                                      switch_latencies, writing_episode)

SEED = 100_000


def test_switch_latency_counts_steps_from_each_true_switch_to_the_predicted_one():
    true = [0, 0, 0, 1, 1, 1, 2, 2, 2, 2, 0, 0]
    predicted = [0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2]  # one step late, two late, never back to autonomous
    assert switch_latencies(true, predicted) == [1, 2, None]
    assert switch_latencies(true, true) == [0, 0, 0]
    early = [0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 0, 0]  # remote predicted a step before the switch: detected at once
    assert switch_latencies(true, early) == [0, 0, 0]
    # A prediction that flickers to the new mode only after the next switch does not count for the earlier one.
    assert switch_latencies([0, 1, 2, 2], [0, 0, 1, 1]) == [None, None]
    assert switch_latencies([2, 2, 2], [0, 1, 2]) == []  # no switch, nothing to time
    with pytest.raises(ValueError, match="equal-length"):
        switch_latencies([0, 1], [0, 1, 1])


@pytest.fixture(scope="module")
def episodes() -> dict:
    """One nominal episode each of the expert, full-time admittance and role switching (writing phase only)."""
    env = gym.make(GYM_ID, human_profile="nominal", render_cameras=False)
    out = {}
    for name, controller in (("expert", ExpertController()),
                             ("admittance", WritingPhaseOnly(AdmittanceController())),
                             ("role switching", WritingPhaseOnly(RoleSwitchingController()))):
        trace = rollout(env, controller, SEED)
        out[name] = (trace, writing_episode(trace, None))
    env.close()
    return out


def test_the_window_is_the_writing_phase_the_task_scores(episodes):
    for name, (trace, metrics) in episodes.items():
        writing = trace.info["writing"]  # the task's own figures, from its handover to the human's release
        assert metrics["phri_s"] == pytest.approx(writing["writing_s"]), name
        modes = trace.mode[::10]  # per step: autonomous, remote, physical, autonomous again, in that order
        assert list(dict.fromkeys(modes.tolist())) == [0, 1, 2] and modes[-1] == 0, name
        for key in PHRI_KEYS:
            assert metrics[key] == pytest.approx(writing[key], rel=1e-3, abs=1e-3), (name, key)
        assert metrics["tracking_error_mm"] == pytest.approx(writing["tracking_error_m"] * 1000)
        assert 0.0 <= metrics["theta_deg"] <= 180.0 and 0.0 <= metrics["mu"] <= 1.0 and metrics["handed_over"] == 1.0


def test_the_expert_succeeds_and_the_controllers_write_with_the_human(episodes):
    expert, admittance, leader = (episodes[k][1] for k in ("expert", "admittance", "role switching"))
    assert expert["success"] == 1.0 and expert["theta_deg"] < 60 and expert["mu"] > 0.8
    # The controllers really act in the writing phase: other forces than the expert's, still following the push.
    assert abs(admittance["theta_deg"] - expert["theta_deg"]) > 1.0 and admittance["mu"] > 0.5
    assert abs(leader["theta_deg"] - admittance["theta_deg"]) > 1.0
    assert admittance["tracking_error_mm"] < 10.0  # the human still drew the letter through the compliant arm
    trace = episodes["admittance"][0]
    assert trace.info["writing"]["writing_s"] > 1.0 and trace.steps < 320  # released, put back before the limit


def test_comparison_rows_cover_every_method_and_profile_in_standard_json():
    result = run_writing_comparison({}, seeds=[SEED], profiles=["hesitant"], progress=False)
    json.dumps(result, allow_nan=False)
    rows = {(r["method"], r["profile"]): r for r in result["rows"]}
    methods = ("full-time admittance", "role switching", "expert (privileged)")
    assert set(rows) == {(m, p) for m in methods for p in ("hesitant", "all")}
    for method in methods:
        row = rows[(method, "all")]
        assert row["episodes"] == 1 and row["handed_over"] == 1.0 and np.isfinite(row["theta_deg"])
        assert row["switch_latency_steps"] is None and row["missed_switches"] is None  # no mode head
    assert rows[("expert (privileged)", "all")]["success_rate"] == 1.0
    table = markdown_table(result["rows"], TABLE_COLUMNS)
    assert table.splitlines()[0].startswith("| method | profile | episodes | success_rate | handed_over | theta_deg")
    with pytest.raises(ValueError, match="held-out seeds"):
        run_writing_comparison({}, seeds=[3], profiles=["nominal"], progress=False)


def test_the_report_stage_skips_without_the_task_and_caches_its_result(tmp_path):
    from dataclasses import replace

    from idagc_bench import cli, sizes
    from idagc_bench.runner import Runner

    runner = Runner(tmp_path)
    without = cli.stage_writing(runner, replace(sizes.SMOKE, tasks=sizes.TASKS), tmp_path, {}, "cpu")
    assert cli._writing_section(without) == (f"Skipped: {sizes.WRITING} is not among the tasks of the smoke size "
                                             f"({', '.join(sizes.TASKS)}).")
    assert not (tmp_path / "writing.json").exists()
    # The controllers and the expert only (no checkpoint), 5 steps: the stage's plumbing, cached in writing.json.
    result = cli.stage_writing(runner, sizes.SMOKE, tmp_path, {}, "cpu")
    assert result["seeds"] == [100_000] and result["max_steps"] == 5 and (tmp_path / "writing.json").is_file()
    assert cli.stage_writing(runner, sizes.SMOKE, tmp_path, {}, "cpu") == result
    notes = [c for c in json.loads((tmp_path / "commands.json").read_text()) if c["stage"] == "writing_references"]
    assert len(notes) == 1  # the second call read the cache
    section = cli._writing_section(result)
    assert "the privileged expert fetches the marker" in section and "Per profile:" in section
    assert "| role switching | all | 1 | 0.00 | 0.00 | - |" in section  # 5 steps: never handed over, no figures
