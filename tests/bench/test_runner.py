"""The report's command ledger: every output's command, once."""

import json

import pytest

from idagc_bench.runner import Runner, StageFailed


def test_a_stage_run_again_replaces_its_ledger_entry(tmp_path):
    runner = Runner(tmp_path)
    runner.run("probe", ["python", "-c", "print('first')"])
    runner.note("intent", "in-process: first", 1.0)
    runner.run("probe", ["python", "-c", "print('second')"])
    ledger = json.loads((tmp_path / "commands.json").read_text())
    assert [entry["stage"] for entry in ledger] == ["intent", "probe"]
    assert "second" in ledger[-1]["command"] and (tmp_path / ledger[-1]["log"]).read_text() == "second\n"
    with pytest.raises(StageFailed, match="exit 3"):
        runner.run("probe", ["python", "-c", "raise SystemExit(3)"])
    assert json.loads((tmp_path / "commands.json").read_text())[-1]["exit_code"] == 3


def test_threads_reach_the_command_and_the_ledger(tmp_path):
    runner = Runner(tmp_path)
    read = ["python", "-c", "import os; print(os.environ['OMP_NUM_THREADS'])"]
    runner.run("threads", read, threads=3)
    entry = json.loads((tmp_path / "commands.json").read_text())[-1]
    assert entry["command"].startswith("OMP_NUM_THREADS=3 ") and (tmp_path / entry["log"]).read_text() == "3\n"


def test_two_runners_sharing_out_keep_each_others_entries(tmp_path):
    main, beside = Runner(tmp_path), Runner(tmp_path)  # two reports on one OUT, writing in turns
    main.note("train_idagc", "in-process: main", 1.0)
    beside.note("train_idagc_no_film", "in-process: beside", 1.0)
    main.note("intent", "in-process: main", 1.0)
    stages = [entry["stage"] for entry in json.loads((tmp_path / "commands.json").read_text())]
    assert stages == ["train_idagc", "train_idagc_no_film", "intent"]
