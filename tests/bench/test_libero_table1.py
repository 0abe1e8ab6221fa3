"""The Table I analog's summary: each seed's success, their mean and the resampled 95 % interval, from the
eval_info.json files `lerobot-eval --env.type=libero` writes (their layout in LeRobot 0.6.1)."""

import json

from idagc_bench.libero import table1
from idagc_bench.sizes import slug


def write_eval_info(path, successes_per_task):
    flat = [s for task in successes_per_task for s in task]
    info = {"per_task": [{"task_id": i, "metrics": {"successes": task}} for i, task in enumerate(successes_per_task)],
            "overall": {"pc_success": 100.0 * sum(flat) / len(flat), "n_episodes": len(flat)}}
    path.mkdir(parents=True)
    (path / "eval_info.json").write_text(json.dumps(info))


def test_collect_reports_each_seed_their_mean_and_an_interval(tmp_path):
    row = table1.CPU.rows[0]
    per_seed = {1000: [[True] * 10, [True] * 5 + [False] * 5], 1001: [[True] * 10, [False] * 10],
                1002: [[True] * 8 + [False] * 2, [True] * 10]}
    for seed, successes in per_seed.items():
        write_eval_info(tmp_path / "eval" / "libero_90" / f"{slug(row)}_seed_{seed}", successes)

    cell = table1.collect({"libero_90": [9, 12]}, table1.CPU, tmp_path)[row]["libero_90"]
    assert cell["seeds"] == [75.0, 50.0, 90.0]
    assert abs(cell["pc_success"] - 215 / 3) < 1e-9
    low, high = cell["ci95"]
    assert 40.0 <= low < cell["pc_success"] < high <= 100.0
    assert "71.7 [" in table1.markdown({row: {"libero_90": cell}}, {"libero_90": [9, 12]}, table1.CPU)


def test_rows_without_an_evaluation_are_left_out(tmp_path):
    assert table1.collect({"libero_90": [9]}, table1.CPU, tmp_path) == {}
