"""The report's one episode split: whole episodes, a held-out profile apart, and the policy trained on it only."""

import dataclasses
import json
from collections import Counter

import numpy as np
import pytest

from idagc_bench.cli import _held_out_section, stage_split, stage_train
from idagc_bench.intent_data import IntentSet, read_manifest, split_episodes
from idagc_bench.intent_eval import evaluate, slices
from idagc_bench.runner import Runner
from idagc_bench.sizes import SMOKE

PROFILES = ("nominal", "hesitant", "aggressive", "oscillatory", "conflicting")


class RecordingRunner(Runner):
    """Records the commands instead of running them; in-process notes go to the ledger as usual."""

    def __init__(self, out):
        super().__init__(out)
        self.calls = []

    def run(self, name, args, threads=None, log=None, append=False):
        self.calls.append((name, args))


def test_split_is_by_whole_episodes_and_keeps_the_held_out_profile_out_of_train_and_test():
    profiles = {e: PROFILES[e % 5] for e in range(20)}
    split = split_episodes(profiles, 0.2, seed=0, held_out_profile="hesitant")
    train, test, held = (set(split[k]) for k in ("train_episodes", "test_episodes", "held_out_episodes"))
    assert held == {e for e, p in profiles.items() if p == "hesitant"}
    assert not train & test and not (train | test) & held and train | test | held == set(profiles)
    assert len(test) == round(0.2 * 16)
    assert split == split_episodes(profiles, 0.2, seed=0, held_out_profile="hesitant")
    assert split["held_out_profile"] == "hesitant" and split["seed"] == 0


def test_split_without_the_profile_is_the_plain_split_and_too_few_episodes_fail():
    profiles = {e: "nominal" for e in range(6)}
    absent = split_episodes(profiles, 0.2, seed=0, held_out_profile="hesitant")
    plain = split_episodes(profiles, 0.2, seed=0)
    assert absent["held_out_episodes"] == [] and absent["train_episodes"] == plain["train_episodes"]
    with pytest.raises(ValueError, match="at least 2 others"):
        split_episodes({0: "hesitant", 1: "hesitant", 2: "nominal"}, held_out_profile="hesitant")


def _intent_set(profiles, after_change):
    n = len(profiles)
    return IntentSet(X=np.zeros((n, 5, 12), np.float32), Y=np.zeros((n, 100, 6), np.float32),
                     mask=np.ones((n, 100), np.float32), mode=np.zeros(n, np.int64), episode=np.arange(n),
                     index=np.arange(n), profile=np.array(profiles), task=np.array([""] * n),
                     after_change=np.array(after_change))


def test_in_distribution_slices_leave_out_the_held_out_profile():
    test = _intent_set(["a", "a", "b", "h", "h"], [True, False, True, True, False])
    groups = slices(test, "h")
    assert set(groups) == {"all", "after intent change", "profile a", "profile b", "held-out profile h"}
    assert groups["all"].tolist() == [True, True, True, False, False]
    assert groups["after intent change"].tolist() == [True, False, True, False, False]
    assert groups["held-out profile h"].tolist() == [False, False, False, True, True]
    from idagc_bench.baselines import ConstantVelocityBaseline

    rows = evaluate({"cv": ConstantVelocityBaseline()}, test.subset(np.arange(3)), test, "h", progress=False)
    assert {r["slice"]: r["frames"] for r in rows}["held-out profile h"] == 2
    with pytest.raises(ValueError, match="held-out profile"):
        evaluate({"cv": ConstantVelocityBaseline()}, test, test, "h", progress=False)


def test_report_says_when_the_held_out_profile_was_not_recorded():
    intent = {"split": {"held_out_profile": "hesitant", "held_out_episodes": []}, "rows": []}
    assert "no episode of the held-out profile hesitant" in _held_out_section(intent, ["method"])
    intent = {"split": {"held_out_profile": "hesitant", "held_out_episodes": [3]}, "held_out_frames": 7,
              "rows": [{"method": "lstm", "slice": "held-out profile hesitant"}, {"method": "lstm", "slice": "all"}]}
    section = _held_out_section(intent, ["method", "slice"])
    assert "| lstm | held-out profile hesitant |" in section and "| lstm | all |" not in section


@pytest.fixture
def split_of_recording(recorded_dataset, tmp_path):
    """stage_split on the real tiny recording, holding out its rarest profile: (runner, size, out, root, split)."""
    _, root = recorded_dataset
    counts = Counter(e["human_profile"] for e in read_manifest(root)["episodes"])
    size = dataclasses.replace(SMOKE, held_out_profile=min(counts, key=counts.get))
    runner = RecordingRunner(tmp_path)
    return runner, size, tmp_path, root, stage_split(runner, size, tmp_path, root)


def test_split_json_records_the_split_of_the_recording(split_of_recording):
    runner, size, out, root, split = split_of_recording
    assert json.loads((out / "split.json").read_text()) == split
    profile_of = {e["episode_index"]: e["human_profile"] for e in read_manifest(root)["episodes"]}
    assert split["held_out_episodes"] and split["held_out_profile"] == size.held_out_profile
    assert {profile_of[e] for e in split["held_out_episodes"]} == {size.held_out_profile}
    assert size.held_out_profile not in {profile_of[e] for e in split["train_episodes"] + split["test_episodes"]}
    n_notes = len(runner.commands)
    assert stage_split(runner, size, out, root) == split and len(runner.commands) == n_notes  # unchanged: no rewrite


def _episodes_flag(args):
    (flag,) = [a for a in args if a.startswith("--dataset.episodes=")]
    return flag.removeprefix("--dataset.")


def test_train_command_carries_the_train_episodes_of_split_json(split_of_recording):
    import draccus
    from lerobot.configs.default import DatasetConfig

    runner, size, out, root, _ = split_of_recording
    train_episodes = json.loads((out / "split.json").read_text())["train_episodes"]
    stage_train(runner, size, out, root, "IDAGC", "cpu", train_episodes)
    ((name, args),) = runner.calls
    assert name == "train_idagc"
    parsed = draccus.parse(DatasetConfig, args=["--repo_id=local/x", f"--{_episodes_flag(args)}"])
    assert parsed.episodes == train_episodes  # what lerobot-train will read


def _fake_checkpoint(out, episodes, step=SMOKE.train_steps):
    checkpoint = out / "train" / "idagc" / "checkpoints" / "last" / "pretrained_model"
    checkpoint.mkdir(parents=True)
    (checkpoint / "model.safetensors").write_bytes(b"")
    (checkpoint / "train_config.json").write_text(json.dumps({"dataset": {"episodes": episodes},
                                                              "steps": SMOKE.train_steps}))
    (checkpoint.parent / "training_state").mkdir()
    (checkpoint.parent / "training_state" / "training_step.json").write_text(json.dumps({"step": step}))
    (out / "eval" / "idagc").mkdir(parents=True)
    for name in ("intent.json", "phri.json"):
        (out / name).write_text("{}")


def test_a_checkpoint_trained_on_other_episodes_is_retrained_with_what_came_from_it(tmp_path):
    _fake_checkpoint(tmp_path, None)  # an older report: trained on every episode
    runner = RecordingRunner(tmp_path)
    stage_train(runner, SMOKE, tmp_path, tmp_path / "data", "IDAGC", "cpu", [0, 2, 3])
    assert [name for name, _ in runner.calls] == ["train_idagc"]
    assert _episodes_flag(runner.calls[0][1]) == "episodes=[0,2,3]"
    assert not any((tmp_path / p).exists() for p in ("train/idagc", "eval/idagc", "intent.json", "phri.json"))
    assert any(c["stage"] == "drop_idagc" for c in runner.commands)


def test_a_checkpoint_trained_on_the_train_episodes_is_kept(tmp_path):
    _fake_checkpoint(tmp_path, [0, 2, 3])
    runner = RecordingRunner(tmp_path)
    checkpoint = stage_train(runner, SMOKE, tmp_path, tmp_path / "data", "IDAGC", "cpu", [0, 2, 3])
    assert runner.calls == [] and (checkpoint / "model.safetensors").is_file() and (tmp_path / "intent.json").is_file()


def test_a_run_that_stopped_early_is_resumed_not_retrained(tmp_path):
    _fake_checkpoint(tmp_path, [0, 2, 3], step=SMOKE.train_steps // 2)
    runner = RecordingRunner(tmp_path)
    stage_train(runner, SMOKE, tmp_path, tmp_path / "data", "IDAGC", "cpu", [0, 2, 3])
    ((name, args),) = runner.calls
    assert name == f"resume_idagc_from_{SMOKE.train_steps // 2}" and "--resume=true" in args
    assert (tmp_path / "intent.json").is_file()  # nothing computed from it is dropped: it is continued
