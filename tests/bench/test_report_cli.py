"""`idagc-report` end to end at smoke size: every stage runs for real and every table and figure is written."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from idagc_bench.intent_data import read_manifest
from idagc_bench.train_log import parse_train_log

BIN = Path(sys.executable).parent
REPEAT_SEEDS = ["--repeat-seeds", "1001"]  # IDAGC trained a second time, with lerobot-train --seed=1001


def test_train_log_parser_reads_counters_and_policy_metrics(tmp_path):
    log = tmp_path / "train.log"
    log.write_text("noise\nINFO ot_train.py:641 step:1K smpl:16K ep:55 epch:3.04 loss:2.617 grdn:2.0 "
                   "lr:3.0e-04 smp/s:14 bc:0.125 kl:1.036\nstep:1K without a loss\n")
    (row,) = parse_train_log(log)
    assert row == {"step": 1000, "loss": 2.617, "grdn": 2.0, "lr": 3.0e-4, "smp/s": 14.0, "bc": 0.125, "kl": 1.036}


@pytest.fixture(scope="module")
def smoke_report(tmp_path_factory):
    work = tmp_path_factory.mktemp("report")
    result = subprocess.run(
        [str(BIN / "idagc-report"), "--size", "smoke", "--out", str(work / "out"), "--report-dir", str(work / "report"),
         *REPEAT_SEEDS, "--kept-runs", str(work / "kept")], capture_output=True, text=True, timeout=1200,
    )
    assert result.returncode == 0, result.stderr[-4000:]
    return work


def test_results_json_holds_every_number_of_the_report(smoke_report):
    from idagc_bench.results import INTENT_METRICS, SCHEMA_VERSION, WRITING_METRICS, markdown_success_table

    results = json.loads((smoke_report / "report" / "results.json").read_text())
    assert results["schema_version"] == SCHEMA_VERSION and results["size"] == "smoke"
    assert re.fullmatch(r"[0-9a-f]{40}(\+dirty)?", results["commit"]) and "--size smoke" in results["command"]
    assert results["seeds"]["train"] == [1000, 1001] and results["seeds"]["eval_from"] == 100000
    idagc = results["success"]["IDAGC"]  # the seed-1001 row is grouped under its method
    assert "IDAGC (seed 1001)" not in results["success"] and "IDAGC, paper acting" in results["success"]
    assert set(idagc) == {"PHRIObstacle-v0", "RemoteHandover-v0", "GuidedPlace-v0", "WritingAssist-v0"}
    assert set(results["success"]["IDAGC, held-out letter"]) == {"WritingAssist-v0"}
    for entry in idagc.values():
        assert set(entry["per_seed"]) == {"1000", "1001"}
        values = [r["success"] for r in entry["per_seed"].values()]
        assert entry["mean"]["success"] == pytest.approx(sum(values) / 2)
        assert entry["mean"]["episodes"] == sum(r["episodes"] for r in entry["per_seed"].values()) == 4
    intent_methods = {r["method"] for r in results["intent"]}
    assert {"IDAGC (HIE)", "constant_velocity", "oracle (human's plan, privileged)"} <= intent_methods
    headroom = results["intent_headroom"]  # {method: {slice: {ratio, headroom_closed, why}}}
    assert set(headroom) == {"IDAGC (HIE)", "HIE alone (baselines' training)"}
    for per_slice in headroom.values():
        assert set(per_slice) == {"all", "after intent change"}
        for entry in per_slice.values():
            assert set(entry) == {"ratio", "headroom_closed", "why"}
            assert (entry["headroom_closed"] is None) == (entry["why"] is not None)
    assert headroom["IDAGC (HIE)"]["all"]["ratio"] > 0  # the smoke test split always has an "all" slice
    assert all(set(INTENT_METRICS[:2]) <= set(r) for r in results["intent"])
    for entry in idagc.values():
        low, high = entry["mean"]["ci95"]
        assert 0 <= low <= entry["mean"]["success"] <= high <= 100
    curve_steps = sorted({p["step"] for p in results["curve"]})
    assert curve_steps == [2, 4] and len(results["curve"]) == 8  # the step-2 checkpoint and the last, per task
    phri = {r["method"] for r in results["phri"] if r["profile"] == "all"}
    assert "full-time admittance" in phri and all({"theta_deg", "i_asst_n", "mu"} <= set(r) for r in results["phri"])
    writing = {(r["method"], r["profile"]): r for r in results["writing"]}
    writing_methods = ("IDAGC", "IDAGC, held-out letter", "full-time admittance", "role switching",
                       "expert (privileged)")  # the seed-1000 run only; the seed-1001 one is not a row here
    assert set(writing) == {(m, p) for m in writing_methods for p in ("nominal", "all")}
    for row in writing.values():
        assert set(WRITING_METRICS) <= set(row) and row["episodes"] == 1 and row["success_rate"] in (0.0, 1.0)
    # IDAGC's mode head was read every step (no switch in 5 steps: none missed); the others have none.
    assert writing[("IDAGC", "all")]["missed_switches"] == 0.0
    assert writing[("expert (privileged)", "all")]["missed_switches"] is None
    table = markdown_success_table(results)
    assert table.splitlines()[0] == "| method | PHRIObstacle | RemoteHandover | GuidedPlace | WritingAssist |"
    assert any(line.startswith("| IDAGC | ") and " / " in line for line in table.splitlines())


def test_report_has_every_table_and_figure(smoke_report):
    report = smoke_report / "report"
    for name in ("index.md", "train_loss.png", "success.png", "success_curve.png", "intent_example.png", "phri.png"):
        assert (report / name).is_file() and (report / name).stat().st_size > 0, name
    text = (report / "index.md").read_text()
    for heading in ("## Dataset", "## Training", "## Task success", "## Intent estimation",
                    "## Physical interaction quality", "### Writing task (the paper's Figs. 7-8)", "## Commands"):
        assert heading in text, heading
    success_section = text.split("## Task success")[1].split("## Intent estimation")[0]
    success_rows = [line for line in success_section.splitlines() if line.startswith("| IDAGC |") and "[" not in line]
    assert len(success_rows) == 2  # success, then progress (share of the task's stages reached)
    success, progress = ([float(v) for v in row.strip("|").split("|")[1:]] for row in success_rows)
    for values in (success, progress):  # four task columns, each a parsable percentage
        assert len(values) == 4 and all(0.0 <= v <= 100.0 for v in values)
    assert all(p >= s for s, p in zip(success, progress))  # a success reaches every stage
    paper_rows = [line for line in success_section.splitlines() if line.startswith("| IDAGC, paper acting |")]
    assert len(paper_rows) == 3  # success, its interval, progress
    seed_rows = [line for line in success_section.splitlines() if line.startswith("| IDAGC (seed 1001) |")]
    assert len(seed_rows) == 2
    (interval_row,) = [line for line in success_section.splitlines() if line.startswith("| IDAGC |") and "[" in line]
    seed_success = [float(v) for v in seed_rows[0].strip("|").split("|")[1:]]
    for cell, first, second in zip(interval_row.strip("|").split("|")[1:], success, seed_success, strict=True):
        mean, low, high, a, b = map(float, re.fullmatch(r" (\S+) \[(\S+), (\S+)\] \((\S+) / (\S+)\) ", cell).groups())
        assert (a, b) == (round(first), round(second)) and low <= mean <= high
        assert abs(mean - (first + second) / 2) <= 0.5
    assert "| PHRIObstacle | past the obstacle → guided to the goal → at the goal |" in success_section
    assert "Bound: \"oracle (human's plan, privileged)\" knows the scripted human's hidden plan" in text
    assert re.search(r"Goal \(after intent change: ratio <= 0.7 and headroom closed >= 0.5\): IDAGC \(HIE\) "
                     r"(met|NOT met|not checked)", text)
    intent_rows = [line for line in text.splitlines() if re.match(r"\| (IDAGC \(HIE\)|lstm) \| all \|", line)]
    assert len(intent_rows) == 2
    for row in intent_rows:
        float(row.strip("|").split("|")[3])  # e_avg_mm parses
    assert re.search(r"epochs run:\n.*HIE alone \(baselines' training\) 1\b", text)  # smoke: at most 1 epoch
    phri_section = text.split("## Physical interaction quality")[1].split("### Writing task")[0]
    phri_rows = [line for line in phri_section.splitlines()
                 if line.startswith(("| IDAGC | all |", "| full-time admittance | all |", "| role switching | all |"))]
    assert len(phri_rows) == 3
    writing = text.split("### Writing task (the paper's Figs. 7-8)")[1].split("## Commands")[0]
    assert "Goals: IDAGC writing-phase theta < 60 deg, mu > 0.8" in writing and "Mode-switch latency" in writing
    for method in ("IDAGC", "IDAGC, held-out letter", "full-time admittance", "role switching", "expert (privileged)"):
        rows = [line for line in writing.splitlines() if line.startswith(f"| {method} | ")]
        assert [line.split(" | ")[1] for line in rows] == ["all", "nominal"], method  # both tables


def test_every_number_traces_to_a_logged_command(smoke_report):
    out = smoke_report / "out"
    commands = json.loads((out / "commands.json").read_text())
    stages = {c["stage"] for c in commands}
    assert {"record", "split", "train_idagc", "intent", "phri", "writing_idagc", "writing_references"} <= stages
    episodes = json.loads((out / "writing.json").read_text())["episodes"]
    assert {e["letter"] for e in episodes if e["method"] == "IDAGC, held-out letter"} == {"K"}
    assert "K" not in {e["letter"] for e in episodes if e["method"] != "IDAGC, held-out letter"}
    assert {f"eval_idagc_{t}" for t in ("PHRIObstacle-v0", "RemoteHandover-v0", "GuidedPlace-v0", "WritingAssist-v0")} <= stages
    letter = [c["command"] for c in commands if c["stage"].startswith("eval_idagc_held_out_letter")]
    assert len(letter) == 2  # per training seed
    assert all("--env.letters=K" in c and "--env.task=WritingAssist-v0" in c for c in letter)
    paper = [c["command"] for c in commands if c["stage"].startswith("eval_idagc_paper_acting_")]
    assert len(paper) == 8 and all("--policy.acting.newest_chunk_in_physical=false" in c for c in paper)
    train = {c["stage"]: c["command"] for c in commands if c["stage"].startswith("train_")}
    assert "--seed=1000" in train["train_idagc"] and "--seed=1001" in train["train_idagc_seed_1001"]
    assert str(out / "train" / "idagc_seed_1001") in train["train_idagc_seed_1001"]
    assert all(c["exit_code"] == 0 for c in commands)
    for c in commands:
        if "log" in c:
            assert (out / c["log"]).is_file()
    # A second run finds every stage's output and only rewrites the report.
    again = subprocess.run([str(BIN / "idagc-report"), "--size", "smoke", "--out", str(out), "--report-dir",
                            str(smoke_report / "report"), *REPEAT_SEEDS], capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr[-3000:]
    assert len(json.loads((out / "commands.json").read_text())) == len(commands)


def test_policy_and_baselines_train_on_split_json_and_the_held_out_profile_is_reported(smoke_report):
    out = smoke_report / "out"
    split = json.loads((out / "split.json").read_text())
    config = json.loads((out / "train/idagc/checkpoints/last/pretrained_model/train_config.json").read_text())
    assert config["dataset"]["episodes"] == split["train_episodes"]
    assert json.loads((out / "intent.json").read_text())["split"] == split
    profile_of = {e["episode_index"]: e["human_profile"] for e in read_manifest(out / "data")["episodes"]}
    assert split["held_out_profile"] not in {profile_of[e] for e in split["train_episodes"] + split["test_episodes"]}
    text = (smoke_report / "report" / "index.md").read_text()
    held_out = f"held-out profile {split['held_out_profile']}"
    if split["held_out_episodes"]:
        held_rows = [line for line in text.splitlines() if re.match(rf"\| [^|]+ \| {held_out} \|", line)]
        assert len(held_rows) == 7  # the policy's HIE, the HIE alone, four baselines and the oracle
        ratio_lines = text.split("e_avg over 1 s / the best baseline's, per slice")[1].split("\n\n")[0]
        assert re.search(r"- IDAGC \(HIE\): .*\ball \d", ratio_lines) and held_out not in ratio_lines
    else:
        assert f"no episode of the held-out profile {split['held_out_profile']}" in text


@pytest.mark.parametrize("recorded, size_change, message", [
    ({"action_noise": 0.0, "settle_steps": 0}, {}, "action noise 0.0 m"),
    ({"action_noise": 0.01}, {"settle_steps": 10}, "0 settle steps"),
])
def test_a_recording_made_with_other_settings_is_refused_not_extended(tmp_path, recorded, size_change, message):
    from dataclasses import replace

    from idagc_bench import cli, sizes
    from idagc_bench.intent_data import MANIFEST
    from idagc_bench.runner import Runner

    (tmp_path / "data" / MANIFEST).parent.mkdir(parents=True)
    (tmp_path / "data" / MANIFEST).write_text(json.dumps({**recorded, "episodes": []}))
    with pytest.raises(cli.StageFailed, match=message):
        cli.stage_record(Runner(tmp_path), replace(sizes.SMOKE, **size_change), tmp_path)


@pytest.mark.parametrize("seeds, message", [("1000", "differ from the training seed"), ("1001,1001", "distinct"),
                                            ("1001,x", "comma-separated integer seeds")])
def test_bad_repeat_seeds_are_refused_before_any_stage_runs(tmp_path, capsys, seeds, message):
    from idagc_bench import cli

    with pytest.raises(SystemExit) as exit_info:
        cli.main(["--size", "smoke", "--out", str(tmp_path / "out"), "--repeat-seeds", seeds])
    assert exit_info.value.code == 2 and message in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_runs_side_by_side_keep_only_the_curve_checkpoints(smoke_report):
    commands = json.loads((smoke_report / "out" / "commands.json").read_text())
    train = {c["stage"]: c for c in commands if c["stage"].startswith("train_")}
    assert all("--save_freq=1" in c["command"] and "OMP_NUM_THREADS=1 " in c["command"] for c in train.values())
    for run in ("idagc", "idagc_seed_1001"):
        kept = sorted(p.name for p in (smoke_report / "out" / "train" / run / "checkpoints").iterdir())
        assert kept == ["000002", "000004", "last"]


def test_an_interrupted_training_resumes_from_its_last_checkpoint(smoke_report, tmp_path):
    """A report stopped mid-training (a killed session) continues the run with `lerobot-train --resume`."""
    import os
    import shutil

    from idagc_bench import cli, sizes
    from idagc_bench.runner import Runner

    out = tmp_path / "out"
    shutil.copytree(smoke_report / "out" / "data", out / "data")
    run_dir = out / "train" / "idagc_seed_1001"
    shutil.copytree(smoke_report / "out" / "train" / "idagc_seed_1001", run_dir, symlinks=True)
    shutil.rmtree(run_dir / "checkpoints" / "000004")  # as if killed after the step-2 checkpoint
    (run_dir / "checkpoints" / "last").unlink()
    (run_dir / "checkpoints" / "last").symlink_to("000002")
    split = json.loads((smoke_report / "out" / "split.json").read_text())
    config_path = run_dir / "checkpoints" / "000002" / "pretrained_model" / "train_config.json"
    config = json.loads(config_path.read_text())  # the copy trains into its own dirs
    config["output_dir"], config["dataset"]["root"] = str(run_dir), str(out / "data")
    config_path.write_text(json.dumps(config))

    os.environ.setdefault("MUJOCO_GL", "egl")
    checkpoint = cli.stage_train(Runner(out), sizes.SMOKE, out, out / "data", "IDAGC", "cpu",
                                 split["train_episodes"], seed=1001)
    state = json.loads((checkpoint.parent / "training_state" / "training_step.json").read_text())
    assert state["step"] == 4 and (checkpoint / "model.safetensors").is_file()
    (entry,) = json.loads((out / "commands.json").read_text())
    assert entry["stage"] == "resume_idagc_seed_1001_from_2" and "--resume=true" in entry["command"]


def test_a_kept_run_is_taken_instead_of_trained_again(smoke_report, tmp_path):
    """The next session's report (a fresh work dir, the kept files from git) trains only TRAIN_SEED's run."""
    import shutil
    from dataclasses import replace

    from idagc_bench import cli, sizes
    from idagc_bench.runner import Runner

    kept = smoke_report / "kept"
    assert sorted(p.name for p in kept.iterdir()) == ["idagc_seed_1001.json"]  # TRAIN_SEED's checkpoint is read later
    results = json.loads((smoke_report / "report" / "results.json").read_text())
    assert results["kept_runs"] == {}  # the first report trained everything itself
    out = tmp_path / "out"
    shutil.copytree(smoke_report / "out", out, symlinks=True, ignore=shutil.ignore_patterns("*seed_1001*"))
    (out / "commands.json").unlink()
    size = replace(sizes.SMOKE, repeat_seeds=(1001,))
    split = json.loads((out / "split.json").read_text())
    methods = cli.stage_methods(Runner(out), size, out, out / "data", split, "cpu", kept)
    assert set(methods.checkpoints) == {"IDAGC"} and not (out / "train" / "idagc_seed_1001").exists()
    evaluations = methods.evaluations
    assert evaluations["IDAGC (seed 1001)"] == json.loads((kept / "idagc_seed_1001.json").read_text())["rows"][
        "IDAGC (seed 1001)"]
    assert list(evaluations)[:2] == ["IDAGC", "IDAGC, paper acting"]  # each method's rows in the table's order
    assert set(methods.writing) == {"IDAGC"}  # the training seed's run writes; it was trained, not kept
    assert set(methods.taken_from) == {"IDAGC (seed 1001)", "IDAGC, paper acting (seed 1001)", "IDAGC, held-out letter (seed 1001)"}
    stages = [c["stage"] for c in json.loads((out / "commands.json").read_text())]
    assert "kept_idagc_seed_1001" in stages and not any(s.startswith(("train_", "eval_")) for s in stages)

    # Another method's training-seed run comes back with its WritingAssist episodes, which need its checkpoint.
    from idagc_bench import kept_runs

    both = replace(sizes.SMOKE, methods=("IDAGC", "BAKU"))
    baku = {"rows": {"BAKU": evaluations["IDAGC"]}, "writing": methods.writing["IDAGC"]}  # any well-formed result
    kept_runs.save(tmp_path / "kept", "BAKU", 1000, kept_runs.fingerprint(both, "BAKU", 1000, split["train_episodes"]),
                   baku)
    again = cli.stage_methods(Runner(out), both, out, out / "data", split, "cpu", tmp_path / "kept")
    assert set(again.checkpoints) == {"IDAGC"} and again.writing["BAKU"] == baku["writing"]
    assert again.evaluations["BAKU"] == baku["rows"]["BAKU"] and set(again.taken_from) == {"BAKU"}
