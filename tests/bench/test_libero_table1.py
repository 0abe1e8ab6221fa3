"""The Table I analog's summary: each seed's success, their mean and the resampled 95 % interval, from the
eval_info.json files `lerobot-eval --env.type=libero` writes (their layout in LeRobot 0.6.1)."""

import json
import sys
from dataclasses import replace

from idagc_bench.libero import table1
from idagc_bench.runner import Runner, StageFailed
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


def plan_one_chain(tmp_path):
    records, chains = table1.plan({"libero_90": [9, 12]}, table1.CPU, tmp_path)
    assert len(chains) == len(table1.CPU.rows) * len(table1.CPU.seeds)
    return chains[0]


def test_a_recording_cut_short_is_made_again(tmp_path):
    records, _ = table1.plan({"libero_90": [9, 12]}, table1.CPU, tmp_path)
    assert [s.name for s in records] == ["record libero_90"]
    (records[0].fresh_dir / "meta").mkdir(parents=True)  # LeRobot would refuse the existing root
    assert table1._command(records[0]) == records[0].command and not records[0].fresh_dir.exists()


def test_a_training_cut_by_the_session_end_resumes_from_its_last_save(tmp_path):
    train, evaluate = plan_one_chain(tmp_path)
    assert train.marker == train.run_dir / "checkpoints" / "003000" / "pretrained_model" / "config.json"
    assert table1._command(train) == train.command  # nothing there yet: a new run

    (train.run_dir / "logs").mkdir(parents=True)  # killed before its first save: lerobot-train wants a new dir
    assert table1._command(train) == train.command and not train.run_dir.exists()

    saved = train.run_dir / "checkpoints" / "last" / "pretrained_model"
    saved.mkdir(parents=True)
    (saved / "train_config.json").write_text("{}")
    cmd = table1._command(train)
    assert cmd[1:] == [f"--config_path={saved / 'train_config.json'}", "--resume=true"]
    assert table1._command(evaluate) == evaluate.command


def test_a_finished_training_keeps_only_its_final_checkpoint(tmp_path):
    train, _ = plan_one_chain(tmp_path)
    for step in ("000500", "001000", "003000"):
        (train.run_dir / "checkpoints" / step / "pretrained_model").mkdir(parents=True)
    table1._only_final_checkpoint(train)
    assert [p.name for p in (train.run_dir / "checkpoints").iterdir()] == ["003000"]


def test_chains_run_side_by_side_each_in_order(tmp_path):
    def touch_stage(name, path):
        return table1.Stage(name, path, [sys.executable, "-c", f"open({str(path)!r}, 'w').close()"])

    records = [touch_stage("record", tmp_path / "record")]
    chains = [[touch_stage(f"train {k}", tmp_path / f"train{k}"), touch_stage(f"eval {k}", tmp_path / f"eval{k}")]
              for k in range(3)]
    said = []
    table1.run(records, chains, said.append, Runner(tmp_path), jobs=2)
    assert all(stage.marker.exists() for chain in chains for stage in chain)
    finished = [m.split(" in ")[0] for m in said if m.startswith("[ok]")]
    for k in range(3):
        assert finished.index(f"[ok] train {k}") < finished.index(f"[ok] eval {k}")
    said.clear()
    table1.run(records, chains, said.append, Runner(tmp_path), jobs=2)
    assert sorted(said) == sorted(f"[done] {s.name}" for s in records + [s for c in chains for s in c])


def test_a_failing_stage_names_its_log_and_keeps_its_output(tmp_path):
    crash = "print('step 7 of 9'); raise SystemExit(3)"
    stage = table1.Stage("train broken", tmp_path / "never", [sys.executable, "-c", crash])
    try:
        table1.run([stage], [], lambda m: None, Runner(tmp_path))
    except StageFailed as error:
        message = str(error)
    else:
        raise AssertionError("a failing stage must stop the run")
    log = tmp_path / "logs" / "train_broken.log"
    assert "(exit 3)" in message and str(log) in message and "step 7 of 9" in message
    assert "step 7 of 9" in log.read_text()


def test_a_kept_evaluation_comes_back_only_for_the_same_experiment(tmp_path):
    out, kept = tmp_path / "out", tmp_path / "kept"
    _, chains = table1.plan({"libero_90": [9, 12]}, table1.CPU, out)
    first = chains[0]
    write_eval_info(first[-1].marker.parent, [[1, 0, 1], [1, 1, 0]])
    path = table1.save_kept(first, kept, out)
    assert json.loads(path.read_text())["eval_info"]["per_task"][1]["metrics"]["successes"] == [1, 1, 0]

    again = tmp_path / "elsewhere"  # another machine's folder: the fingerprint holds no path
    _, chains = table1.plan({"libero_90": [9, 12]}, table1.CPU, again)
    said = []
    table1.restore_kept(chains, kept, again, said.append)
    assert said[0].startswith(f"[kept] {chains[0][-1].name}")
    assert all(m.startswith("[to run]") for m in said[1:]) and len(said) == len(chains)
    cell = table1.collect({"libero_90": [9, 12]}, table1.CPU, again)[table1.CPU.rows[0]]["libero_90"]
    assert cell["seeds"] == [100.0 * 4 / 6]

    longer = replace(table1.CPU, train_steps=2 * table1.CPU.train_steps)
    _, chains = table1.plan({"libero_90": [9, 12]}, longer, tmp_path / "longer")
    said.clear()
    table1.restore_kept(chains[:1], kept, tmp_path / "longer", said.append)
    assert said[0].startswith("[to run]") and "other train" in said[0] and not chains[0][-1].marker.exists()


def test_a_recording_no_unfinished_chain_reads_is_skipped(tmp_path):
    def touch_stage(name, path, needs=None):
        return table1.Stage(name, path, [sys.executable, "-c", f"open({str(path)!r}, 'w').close()"], needs=needs)

    record = touch_stage("record", tmp_path / "record")
    chain = [touch_stage("train", tmp_path / "train", needs=record), touch_stage("eval", tmp_path / "eval")]
    chain[-1].marker.write_text("{}")  # a kept evaluation
    said, finished = [], []
    table1.run([record], [chain], said.append, Runner(tmp_path), on_done=finished.append)
    assert not record.marker.exists() and not chain[0].marker.exists() and finished == []
    assert said == ["[skipped] record: every chain that reads it is done",
                    "[skipped] train: its chain's evaluation is done", "[done] eval"]
    chain[-1].marker.unlink()
    table1.run([record], [chain], said.append, Runner(tmp_path), on_done=finished.append)
    assert record.marker.exists() and chain[-1].marker.exists() and finished == [chain]
