"""ur5hrc-record and ur5hrc-annotate on the real simulator and expert, read back with LeRobot's loader."""

import contextlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from lerobot.datasets.dataset_tools import remove_feature
from lerobot.datasets.lerobot_dataset import LeRobotDataset

from lerobot_env_ur5hrc.recording import record as record_module
from lerobot_env_ur5hrc.recording.annotate import main as annotate_main
from lerobot_env_ur5hrc.recording.features import dataset_features
from lerobot_env_ur5hrc.recording.manifest import RecordingManifest
from lerobot_env_ur5hrc.recording.rollout import run_episode
from lerobot_env_ur5hrc.recording.simulators import SimulatorPool

BIN = Path(sys.executable).parent
STRIDE = 10  # 100 Hz samples per 10 Hz frame


def episode_columns(dataset: LeRobotDataset, *keys: str) -> list[dict]:
    table = dataset.hf_dataset.select_columns(["episode_index", *keys]).with_format("numpy")
    episode_index = np.asarray(table["episode_index"])
    columns = {key: np.asarray(table[key]) for key in keys}
    return [{key: values[episode_index == e] for key, values in columns.items()} for e in np.unique(episode_index)]


@pytest.fixture(scope="module")
def dataset(recorded_dataset):
    repo_id, root = recorded_dataset
    return LeRobotDataset(repo_id, root=root)


@pytest.fixture(scope="module")
def manifest(recorded_dataset):
    return RecordingManifest.read(recorded_dataset[1])


def test_every_feature_loads_with_its_declared_shape_and_dtype(dataset, manifest):
    declared = dataset_features(manifest.t_obs, manifest.image_size, manifest.video)
    assert dataset.num_episodes == len(manifest.episodes) == 4
    first_frames = np.flatnonzero(np.asarray(dataset.hf_dataset["frame_index"]) == 0)
    for index in first_frames:
        item = dataset[int(index)]
        for key, ft in declared.items():
            if ft["dtype"] in ("image", "video"):
                height, width, channels = ft["shape"]
                assert item[key].shape == (channels, height, width) and item[key].dtype == torch.float32, key
            elif ft["shape"] == (1,):
                assert item[key].shape == () and item[key].dtype == getattr(torch, ft["dtype"]), key
            else:
                assert item[key].shape == ft["shape"] and item[key].dtype == getattr(torch, ft["dtype"]), key
        assert isinstance(item["task"], str) and item["task"]


def test_windows_come_from_the_simulator_with_its_own_length(dataset, manifest):
    env, _ = SimulatorPool(image_size=32).get(manifest.tasks[0], "nominal")
    assert manifest.t_obs == env.observation_space["human"].shape[0]
    assert dataset.meta.features["observation.human"]["info"]["rate_hz"] == manifest.sensor_rate_hz == 100
    assert dataset.meta.fps == manifest.fps == 10
    env.close()


def test_stats_exist_for_the_windows_and_the_labels(dataset):
    # LeRobot's normalizer silently passes keys without stats through: they must be there.
    for key in ("observation.force", "observation.motion", "observation.human", "intent.future"):
        stats = dataset.meta.stats[key]
        assert {"mean", "std", "min", "max"} <= set(stats), key
        assert np.asarray(stats["mean"]).shape == (6,) and np.isfinite(np.asarray(stats["mean"])).all(), key


def test_future_label_equals_the_later_windows(dataset, manifest):
    for episode in episode_columns(dataset, "observation.human", "intent.future", "intent.future_mask"):
        windows, future, mask = episode["observation.human"], episode["intent.future"], episode["intent.future_mask"]
        num_frames, t_obs = len(windows), windows.shape[1]
        for t in range(num_frames):
            for k in range(1, manifest.t_fut + 1):
                later = t + -(-k // STRIDE)
                if later < num_frames:
                    np.testing.assert_array_equal(future[t, k - 1], windows[later, t_obs - 1 - (STRIDE * later - STRIDE * t - k)])
                assert mask[t, k - 1] == (later < num_frames)


def test_human_plan_is_where_the_remote_hand_goes_next(dataset):
    """Off the handle the hand follows its plan exactly, so until the task plans again (the next frame) the
    privileged plan equals the recorded future; coupled, the handle only lags it."""
    checked = 0
    for episode in episode_columns(dataset, "privileged.human_plan", "intent.future", "intent.mode"):
        remote = (episode["intent.mode"].reshape(-1) == 1)[:-1]  # frames with a next frame
        plan, future = episode["privileged.human_plan"][:-1][remote], episode["intent.future"][:-1][remote]
        np.testing.assert_allclose(plan[:, :STRIDE], future[:, :STRIDE, :3], atol=1e-6)
        checked += len(plan)
    assert checked > 0


def test_mode_and_actions_match_a_replay_in_the_env(dataset, manifest):
    simulators = SimulatorPool(image_size=manifest.image_size)
    recorded = episode_columns(dataset, "intent.mode", "action")
    first_of_each_task = {episode.task: episode for episode in reversed(manifest.episodes)}.values()
    for record in first_of_each_task:
        replay = run_episode(*simulators.get(record.task, record.human_profile), seed=record.seed)
        modes = np.array([frame["intent.mode"][0] for frame in replay.frames])
        np.testing.assert_array_equal(recorded[record.episode_index]["intent.mode"], modes)
        np.testing.assert_allclose(
            recorded[record.episode_index]["action"], np.stack([frame["action"] for frame in replay.frames]), atol=1e-6
        )
        assert record.intent_change_frames == replay.intent_change_frames
    simulators.close()


def test_intent_changes_of_the_physical_task_are_in_the_side_file(manifest):
    # The pHRI human always notices the obstacle at least once, so each of its episodes has a change.
    phri = [episode for episode in manifest.episodes if episode.task.startswith("PHRIObstacle")]
    assert phri and all(episode.intent_change_frames for episode in phri)
    for episode in manifest.episodes:
        assert all(0 < frame <= episode.frames for frame in episode.intent_change_frames)


def test_both_collaboration_modes_are_recorded(dataset, manifest):
    modes = set(np.asarray(dataset.hf_dataset["intent.mode"]).tolist())
    assert {1, 2} <= modes, modes
    assert {episode.task for episode in manifest.episodes} == set(manifest.tasks)


def test_card_and_side_file_document_the_recording(recorded_dataset, manifest):
    card = (Path(recorded_dataset[1]) / "README.md").read_text()
    assert f"T_obs = {manifest.t_obs}" in card and f"T_fut = {manifest.t_fut}" in card
    for task in manifest.tasks:
        assert task in card
    for episode in manifest.episodes:
        assert episode.human_profile in card
    info = json.loads((Path(recorded_dataset[1]) / "meta" / "info.json").read_text())
    assert info["features"]["intent.future"]["info"]["length"] == manifest.t_fut


def _config(root: Path, **overrides) -> record_module.RecordConfig:
    settings = dict(tasks=["RemoteHandover-v0"], episodes=3, root=root, repo_id="local/crash", image_size=32)
    return record_module.RecordConfig(**{**settings, **overrides})


def _failing_after(monkeypatch, episodes: int, error: BaseException) -> None:
    """The recorder's simulated episodes raise `error` after `episodes` of them."""
    real_simulated_episodes = record_module.simulated_episodes

    def simulated_then_fail(*args, **kwargs):
        with contextlib.closing(real_simulated_episodes(*args, **kwargs)) as simulated:
            for count, item in enumerate(simulated):
                if count == episodes:
                    raise error
                yield item

    monkeypatch.setattr(record_module, "simulated_episodes", simulated_then_fail)


def test_an_exception_after_one_episode_leaves_a_loadable_video_dataset_that_resumes(tmp_path, monkeypatch):
    root = tmp_path / "crash"
    _failing_after(monkeypatch, 1, RuntimeError("simulator died"))
    with pytest.raises(RuntimeError, match="simulator died"):
        record_module.record(_config(root, keep_failed=True))
    survived = LeRobotDataset("local/crash", root=root)
    assert survived.num_episodes == 1 and survived[len(survived) - 1]["observation.images.front"].shape == (3, 32, 32)

    assert record_module.main(["--task", "RemoteHandover-v0", "--episodes", "1", "--root", str(root), "--repo-id", "x/y"]) == 2
    assert record_module.main(["--task", "RemoteHandover-v0", "--episodes", "1", "--root", str(root), "--repo-id",
                               "local/crash", "--image-size", "32", "--no-video", "--resume"]) == 2  # other features

    monkeypatch.undo()
    record_module.record(_config(root, episodes=1, resume=True, keep_failed=True))
    resumed = LeRobotDataset("local/crash", root=root)
    assert resumed.num_episodes == 2
    seeds = [episode.seed for episode in RecordingManifest.read(root).episodes]
    assert len(set(seeds)) == 2  # the resumed recording continues the seed sequence


def test_ctrl_c_stops_the_cli_with_every_finished_episode_saved(tmp_path, monkeypatch):
    root = tmp_path / "interrupted"
    _failing_after(monkeypatch, 1, KeyboardInterrupt())
    argv = ["--task", "RemoteHandover-v0", "--episodes", "3", "--root", str(root), "--repo-id", "local/interrupted",
            "--image-size", "32", "--no-video", "--keep-failed"]
    assert record_module.main(argv) == 130
    assert LeRobotDataset("local/interrupted", root=root).num_episodes == 1


def test_annotate_cli_recomputes_the_recorders_labels(recorded_dataset, dataset, tmp_path, capsys):
    unlabelled = tmp_path / "unlabelled"
    remove_feature(dataset, ["intent.future", "intent.future_mask", "intent.mode"], output_dir=unlabelled,
                   repo_id="local/unlabelled")
    arguments = ["--root", str(unlabelled), "--repo-id", "local/unlabelled"]
    assert annotate_main(arguments) == 2  # no intent.mode and no --mode
    assert "pass --mode" in capsys.readouterr().err

    subprocess.run([str(BIN / "ur5hrc-annotate"), *arguments, "--mode", "2"], check=True, capture_output=True)
    annotated = LeRobotDataset("local/unlabelled", root=unlabelled)
    for original, recomputed in zip(episode_columns(dataset, "intent.future", "intent.future_mask"),
                                    episode_columns(annotated, "intent.future", "intent.future_mask"), strict=True):
        np.testing.assert_array_equal(original["intent.future"], recomputed["intent.future"])
        np.testing.assert_array_equal(original["intent.future_mask"], recomputed["intent.future_mask"])
    assert set(np.asarray(annotated.hf_dataset["intent.mode"]).tolist()) == {2}
    assert "intent.future" in annotated.meta.stats and "observation.force" in annotated.meta.stats


def test_lerobot_trains_its_own_act_policy_on_a_recording(recorded_dataset, tmp_path):
    repo_id, root = recorded_dataset
    output_dir = tmp_path / "act"
    subprocess.run(
        [
            str(BIN / "lerobot-train"), "--policy.type=act", f"--dataset.repo_id={repo_id}", f"--dataset.root={root}",
            "--policy.pretrained_backbone_weights=null", "--policy.push_to_hub=false", "--policy.device=cpu",
            "--policy.chunk_size=10", "--policy.n_action_steps=10", "--policy.dim_model=64", "--policy.dim_feedforward=128",
            "--num_workers=0", "--batch_size=2", "--steps=3", "--save_freq=3", "--log_freq=1",
            f"--output_dir={output_dir}",
        ],
        check=True,
        capture_output=True,
    )
    assert (output_dir / "checkpoints" / "last" / "pretrained_model" / "model.safetensors").is_file()


def test_action_noise_is_executed_but_the_expert_action_is_recorded():
    simulators = SimulatorPool(image_size=32)
    env, expert = simulators.get("PHRIObstacle-v0", "nominal")
    executed = []
    step = env.step
    env.step = lambda action: executed.append(np.array(action)) or step(action)  # spy on what the env got
    noisy = run_episode(env, expert, seed=3, action_noise=0.01)
    recorded = np.stack([frame["action"] for frame in noisy.frames])
    physical = np.array([frame["intent.mode"][0] == 2 for frame in noisy.frames])
    difference = np.stack(executed) - recorded
    assert physical.sum() > 20 and (~physical).sum() > 5
    assert 0.007 < difference[physical, :3].std() < 0.013, "positions get the noise in physical interaction"
    assert difference[~physical, :3].any(axis=1).all(), "and on the finish to the goal after the human let go"
    assert noisy.success, "which the expert still reaches"
    assert not difference[:, 3:].any(), "orientation and gripper are executed as recorded"
    clean = run_episode(env, expert, seed=3)
    assert not np.allclose(np.stack([f["observation.state"] for f in noisy.frames[5:10]]),
                           np.stack([f["observation.state"] for f in clean.frames[5:10]])), "the noise moved the arm"
    simulators.close()
    with pytest.raises(ValueError, match="action-noise"):
        record_module.check_config(record_module.RecordConfig(tasks=["PHRIObstacle-v0"], episodes=1, root=Path("x"),
                                                              repo_id="a/b", action_noise=-0.1))


def test_action_noise_also_perturbs_the_approaches_to_the_grasp_and_the_slot_and_both_still_succeed():
    simulators = SimulatorPool(image_size=32)
    env, expert = simulators.get("WritingAssist-v0", "nominal")
    executed, approaching = [], []
    step, act = env.step, expert.__call__
    env.step = lambda action: executed.append(np.array(action)) or step(action)
    # run_episode calls expert(obs): a dunder call ignores instance attributes, so spy through a subclass
    expert.__class__ = type("SpiedExpert", (type(expert),), {
        "__call__": lambda self, obs: (lambda a: approaching.append(self.approaching) or a)(act(obs))})
    noisy = run_episode(env, expert, seed=4, action_noise=0.01)
    recorded = np.stack([frame["action"] for frame in noisy.frames])
    difference = np.stack(executed) - recorded
    approaching = np.array(approaching)
    physical = np.array([frame["intent.mode"][0] == 2 for frame in noisy.frames])
    returning = np.array([frame["task"] != noisy.frames[0]["task"] for frame in noisy.frames])
    assert approaching[~returning].sum() >= 5, "the marker's approach lasts several steps"
    assert approaching[returning].sum() >= 3, "so does the way back over the slot"
    assert difference[approaching, :3].any(axis=1).all(), "every approach step is perturbed"
    assert not difference[~approaching & ~physical].any(), "the descent, grasp, lowering and release are not"
    assert noisy.success, "the expert still grasps, writes and puts the marker back"
    simulators.close()


def test_a_task_named_twice_gets_twice_the_episodes_and_one_card_row(tmp_path):
    root = tmp_path / "weighted"
    record_module.record(_config(root, tasks=["PHRIObstacle-v0", "RemoteHandover-v0", "PHRIObstacle-v0"],
                                 episodes=3, video=False, keep_failed=True))
    manifest = RecordingManifest.read(root)
    assert [episode.task for episode in manifest.episodes] == ["PHRIObstacle-v0", "RemoteHandover-v0", "PHRIObstacle-v0"]
    assert manifest.tasks == ["PHRIObstacle-v0", "RemoteHandover-v0"]
    card = (root / "README.md").read_text()
    assert card.count("| `lerobot_env_ur5hrc/PHRIObstacle-v0` | 2 |") == 1
    record_module.record(_config(root, tasks=["GuidedPlace-v0", "GuidedPlace-v0"], episodes=1, video=False,
                                 keep_failed=True, resume=True))
    assert RecordingManifest.read(root).tasks == ["PHRIObstacle-v0", "RemoteHandover-v0", "GuidedPlace-v0"]


def test_settle_steps_record_the_expert_stopping_at_the_goal_after_the_success():
    simulators = SimulatorPool(image_size=32)
    env, expert = simulators.get("PHRIObstacle-v0", "nominal")
    ending = run_episode(env, expert, seed=5)
    settled = run_episode(env, expert, seed=5, settle_steps=10)
    assert ending.success and settled.success and len(settled.frames) == len(ending.frames) + 10
    np.testing.assert_array_equal(np.stack([f["action"] for f in ending.frames]),
                                  np.stack([f["action"] for f in settled.frames[: len(ending.frames)]]))
    ee = np.stack([frame["observation.state"][7:10] for frame in settled.frames])
    speed = np.linalg.norm(np.diff(ee, axis=0), axis=1)  # m per 10 Hz step
    assert speed[len(ending.frames) - 2] > 0.01, "the recording without settling ends in motion"
    assert speed[-3:].max() < 0.002, "settling shows the arm at rest"
    target = env.unwrapped.task_rules.target
    assert np.linalg.norm(ee[-1] - target) < 0.03 and env.unwrapped.task_rules.is_success(env.unwrapped.sim)
    simulators.close()
    with pytest.raises(ValueError, match="settle-steps"):
        record_module.check_config(record_module.RecordConfig(tasks=["PHRIObstacle-v0"], episodes=1, root=Path("x"),
                                                              repo_id="a/b", settle_steps=-1))


def test_goal_label_is_where_the_phase_takes_the_tcp(dataset, manifest):
    """PHRIObstacle's goal is B throughout (the last frame is one step before the expert reaches the 3 cm
    success radius); in the hand-over tasks the object is the goal until it is held, then the human's hand
    leads (mask 0)."""
    columns = episode_columns(dataset, "intent.goal", "intent.goal_mask", "observation.state")
    masks = []
    for record in manifest.episodes:
        episode = columns[record.episode_index]
        mask = episode["intent.goal_mask"].reshape(-1)
        masks.append(mask)
        assert set(mask.tolist()) <= {0.0, 1.0}
        assert not episode["intent.goal"][mask == 0].any()
        if record.task.startswith("PHRIObstacle"):
            assert mask.all()
            np.testing.assert_allclose(episode["intent.goal"], episode["intent.goal"][:1].repeat(len(mask), 0))
            assert np.linalg.norm(episode["observation.state"][-1, 7:10] - episode["intent.goal"][-1]) < 0.05
    assert {0.0, 1.0} <= set(np.concatenate(masks).tolist())


def test_a_failing_simulator_worker_names_its_error():
    from lerobot_env_ur5hrc.recording.episode_workers import Attempt, WorkerError, simulated_episodes

    attempts = [Attempt(task="RemoteHandover-v0", profile="sleepy", seed=0, action_noise=0.0, settle_steps=0)]
    with pytest.raises(WorkerError, match="sleepy"):
        list(simulated_episodes(attempts, image_size=32))
