"""`ur5hrc-record`: run the scripted expert and human, and write the episodes as a LeRobotDataset v3.

    ur5hrc-record --task GuidedPlace-v0 --episodes 50 --root DIR --repo-id local/ur5hrc_place
    ur5hrc-record --task GuidedPlace-v0 RemoteHandover-v0 PHRIObstacle-v0 --human-profile mixed ...

Several tasks go into one dataset, attempt i running task i mod n with seed `--seed` + i (a task named
twice gets twice the attempts). Only successful episodes are kept unless `--keep-failed`; `--settle-steps`
goes on recording the expert for a while after each success. Whatever stops the recording (Ctrl-C,
SIGTERM or SIGHUP, an exception), the dataset is finalized with every finished episode; `--resume` appends
to it later, with the recorded settings and new seeds.
"""

import argparse
import os
import shutil
import signal
import sys
import time
from collections.abc import Iterator
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from lerobot.datasets.io_utils import load_info
from lerobot.datasets.lerobot_dataset import LeRobotDataset
from tqdm import tqdm

from .card import CARD_LICENSE, CARD_TAGS, card_fields, write_dataset_card
from .episode_workers import Attempt, simulated_episodes
from .features import (
    DATASET_FPS,
    FUTURE_KEY,
    FUTURE_LENGTH,
    FUTURE_MASK_KEY,
    MIN_VIDEO_IMAGE_SIZE,
    ROBOT_TYPE,
    SENSOR_RATE_HZ,
    dataset_features,
)
from .image_embedding import batched_image_embedding
from .interrupts import Interrupted, interrupts_deferred, stop_signals_interrupt
from .labels import future_labels, sample_stride
from .manifest import MANIFEST_PATH, EpisodeRecord, RecordingManifest
from .rollout import Episode
from .simulators import MIXED_PROFILE, SimulatorPool, gym_id, human_profiles, profile_for_episode, task_name

MAX_SETTLE_STEPS = 50  # 5 s at 10 Hz
MIN_IMAGE_SIZE = 16  # the env's smallest camera image
# The settings that shape every episode, as RecordConfig and RecordingManifest both name them: a resumed
# recording must use the recorded ones (another --seed repeats episodes, another profile or noise mixes two
# recordings under one manifest).
RESUME_SETTINGS = {
    "seed": "--seed",
    "human_profile": "--human-profile",
    "image_size": "--image-size",
    "video": "--video/--no-video",
    "action_noise": "--action-noise",
    "settle_steps": "--settle-steps",
    "keep_failed": "--keep-failed",
}


@dataclass
class RecordConfig:
    tasks: list[str]
    episodes: int
    root: Path
    repo_id: str
    human_profile: str = "nominal"
    seed: int = 0
    image_size: int = 128
    video: bool = True
    resume: bool = False
    keep_failed: bool = False
    max_attempts: int | None = None  # default: 3 attempts per wanted episode
    push_to_hub: bool = False
    action_noise: float = 0.0  # m, std of the noise on the executed position set-point (recorded: the expert's)
    settle_steps: int = 0  # expert steps still recorded after a success (the robot stopping at its goal)


@dataclass
class RecordSummary:
    root: Path
    attempts: int = 0
    successes: int = 0
    kept: int = 0
    dropped: int = 0
    frames: int = 0
    seconds: float = 0.0
    total_episodes: int = 0


def write_episode(dataset: LeRobotDataset, episode: Episode, stride: int, t_fut: int) -> None:
    """Label the buffered episode from its own human windows and save it as one dataset episode."""
    windows = np.stack([frame["observation.human"] for frame in episode.frames])
    future, mask = future_labels(windows, t_fut, stride)
    for frame, frame_future, frame_mask in zip(episode.frames, future, mask, strict=True):
        # A frame's own "task" (the instruction in force then; a task may change it mid-episode) wins.
        dataset.add_frame({"task": episode.instruction, **frame, FUTURE_KEY: frame_future, FUTURE_MASK_KEY: frame_mask})
    # Encoding the cameras one after the other: a process pool per episode costs more than it saves on few
    # cores, and it breaks under callers whose main module cannot be re-imported.
    dataset.save_episode(parallel_encoding=False)


def mismatched_features(wanted: dict, stored: dict) -> list[str]:
    """The wanted features that the stored dataset lacks or holds with another dtype, shape or names."""
    return [
        key
        for key, ft in wanted.items()
        if key not in stored
        or (stored[key]["dtype"], tuple(stored[key]["shape"]), stored[key]["names"])
        != (ft["dtype"], tuple(ft["shape"]), ft["names"])
    ]


def resume_conflicts(config: RecordConfig, manifest: RecordingManifest) -> list[str]:
    """The settings given for a resumed recording that differ from the recorded ones, described."""
    return [
        f"{flag} was {getattr(manifest, key)!r} when recorded, {getattr(config, key)!r} now"
        for key, flag in RESUME_SETTINGS.items()
        if getattr(manifest, key) is not None and getattr(manifest, key) != getattr(config, key)  # None: not noted
    ]


def check_root_creatable(root: Path) -> None:
    """Fail now, not after the simulators started, where --root cannot be made."""
    ancestor = next(path for path in Path(root).absolute().parents if path.exists())
    if not ancestor.is_dir() or not os.access(ancestor, os.W_OK | os.X_OK):
        raise NotADirectoryError(f"--root {root} cannot be created: {ancestor} is not a writable folder")


def check_config(config: RecordConfig) -> None:
    """Refuse a bad configuration before anything is created."""
    if config.episodes <= 0:
        raise ValueError(f"--episodes must be positive, got {config.episodes}")
    if config.max_attempts is not None and config.max_attempts <= 0:
        raise ValueError(f"--max-attempts must be positive, got {config.max_attempts}")
    if config.seed < 0:
        raise ValueError(f"--seed must be >= 0 (environment seeds are non-negative), got {config.seed}")
    if config.image_size < MIN_IMAGE_SIZE:
        raise ValueError(f"--image-size must be >= {MIN_IMAGE_SIZE}, got {config.image_size}")
    if not 0 <= config.action_noise <= 0.05:
        raise ValueError(f"--action-noise is a std in metres within [0, 0.05], got {config.action_noise}")
    if not 0 <= config.settle_steps <= MAX_SETTLE_STEPS:
        raise ValueError(f"--settle-steps must lie in [0, {MAX_SETTLE_STEPS}], got {config.settle_steps}")
    if not config.tasks:
        raise ValueError("give at least one --task")
    for task in config.tasks:
        gym_id(task)
    if config.video and config.image_size < MIN_VIDEO_IMAGE_SIZE:
        raise ValueError(
            f"--image-size {config.image_size} is too small for AV1 video (the encoder crashes the process below "
            f"{MIN_VIDEO_IMAGE_SIZE} px): use --image-size >= {MIN_VIDEO_IMAGE_SIZE} or --no-video"
        )
    if config.human_profile != MIXED_PROFILE:
        profile_for_episode(config.human_profile, config.seed)
    root = Path(config.root)
    if config.resume and not (root / "meta" / "info.json").is_file():
        raise FileNotFoundError(f"--resume: {root} holds no dataset to append to")
    if not config.resume and root.exists():
        raise FileExistsError(f"{root} already exists: pass --resume to append to it, or choose a new --root")
    if not config.resume:
        check_root_creatable(root)
    if config.resume:
        manifest = RecordingManifest.read(root)
        conflicts = resume_conflicts(config, manifest)
        if conflicts:
            raise ValueError(
                f"--resume: {root} was recorded with other settings: {'; '.join(conflicts)}. Pass the recorded "
                f"values (they are in {root / MANIFEST_PATH}), or record into a new --root"
            )
        mismatched = mismatched_features(dataset_features(manifest.t_obs, config.image_size, config.video),
                                         load_info(root).features)
        if mismatched:
            raise ValueError(
                f"--resume: the features {', '.join(mismatched)} of {root} differ from what ur5hrc-record writes "
                "(an edited dataset or another recorder version): record into a new --root"
            )


def _task_names(tasks: list[str]) -> list[str]:
    """Task names in first-seen order, each once (a task named twice in --task is one task)."""
    return list(dict.fromkeys(task_name(task) for task in tasks))


def _open_dataset(config: RecordConfig, t_obs: int) -> tuple[LeRobotDataset, RecordingManifest]:
    if not config.resume:
        features = dataset_features(t_obs, config.image_size, config.video)
        dataset = LeRobotDataset.create(
            config.repo_id, DATASET_FPS, features, root=config.root, robot_type=ROBOT_TYPE, use_videos=config.video
        )
        manifest = RecordingManifest(
            t_obs=t_obs,
            image_size=config.image_size,
            video=config.video,
            tasks=_task_names(config.tasks),
            human_profile=config.human_profile,
            seed=config.seed,
            action_noise=config.action_noise,
            settle_steps=config.settle_steps,
            keep_failed=config.keep_failed,
        )
        return dataset, manifest
    manifest = RecordingManifest.read(config.root)  # its settings were checked against config's in check_config
    if t_obs != manifest.t_obs:
        raise ValueError(f"--resume: {config.root} has T_obs {manifest.t_obs}, the simulator now gives {t_obs}")
    manifest.keep_failed = config.keep_failed  # noted from now on in manifests written before it was
    dataset = LeRobotDataset.resume(config.repo_id, root=config.root)
    manifest.tasks = _task_names(manifest.tasks + config.tasks)
    return dataset, manifest


def _finish(dataset: LeRobotDataset, manifest: RecordingManifest, config: RecordConfig) -> None:
    """Leave a loadable dataset with every finished episode, its side file and its card."""
    dataset.clear_episode_buffer()  # drop an episode whose writing failed; a no-op between episodes
    dataset.finalize()
    manifest.write(config.root)
    write_dataset_card(config.root, manifest, dataset.meta.info, config.repo_id)


def _keep_episode(dataset, manifest: RecordingManifest, episode: Episode, task: str, profile: str, seed: int) -> None:
    """Write the episode and its manifest entry as one step that Ctrl-C cannot split."""
    with interrupts_deferred():
        write_episode(dataset, episode, sample_stride(DATASET_FPS, SENSOR_RATE_HZ), FUTURE_LENGTH)
        manifest.episodes.append(
            EpisodeRecord(
                episode_index=dataset.meta.total_episodes - 1,
                task=task_name(task),
                instruction=episode.instruction,
                human_profile=profile,
                seed=seed,
                success=episode.success,
                frames=len(episode.frames),
                modes=episode.modes,
                intent_change_frames=episode.intent_change_frames,
            )
        )
        manifest.next_attempt += 1


def _attempts(config: RecordConfig, first: int, count: int) -> Iterator[Attempt]:
    """Attempt i runs task i mod n with seed `config.seed` + i."""
    for attempt in range(first, first + count):
        seed = config.seed + attempt
        yield Attempt(task=config.tasks[attempt % len(config.tasks)], seed=seed,
                      profile=profile_for_episode(config.human_profile, seed), action_noise=config.action_noise,
                      settle_steps=config.settle_steps)


def _record_episodes(config, dataset, manifest: RecordingManifest, summary: RecordSummary) -> None:
    max_attempts = config.max_attempts or 3 * config.episodes
    start = time.perf_counter()
    episodes = simulated_episodes(_attempts(config, manifest.next_attempt, max_attempts), config.image_size)
    with closing(episodes), tqdm(total=config.episodes, unit="episode", desc=f"recording {config.repo_id}",
                                 dynamic_ncols=True) as bar:
        for attempt, episode in episodes:
            keep = episode.success or config.keep_failed
            if keep:
                _keep_episode(dataset, manifest, episode, attempt.task, attempt.profile, attempt.seed)
                summary.kept += 1
                summary.frames += len(episode.frames)
            else:
                manifest.next_attempt += 1
                manifest.dropped_episodes += 1
                summary.dropped += 1
            summary.attempts += 1
            summary.successes += episode.success
            summary.seconds = time.perf_counter() - start
            bar.set_postfix(
                frames_per_s=f"{summary.frames / summary.seconds:.1f}",
                success=f"{summary.successes}/{summary.attempts}",
                dropped=summary.dropped,
                refresh=not keep,
            )
            bar.update(int(keep))
            if summary.kept == config.episodes:
                break
    if summary.kept < config.episodes:
        print(f"warning: only {summary.kept} of {config.episodes} episodes kept in {max_attempts} attempts", file=sys.stderr)


def record(config: RecordConfig) -> RecordSummary:
    """Record `config.episodes` kept episodes; the dataset is finalized however this returns or raises
    (SIGTERM and SIGHUP raise KeyboardInterrupt here, as Ctrl-C does)."""
    check_config(config)
    with stop_signals_interrupt(), batched_image_embedding():
        return _record(config)


def _history_length(config: RecordConfig) -> int:
    """T_obs, the length of the env's 100 Hz history windows."""
    simulators = SimulatorPool(config.image_size)
    try:
        env, _ = simulators.get(config.tasks[0], profile_for_episode(config.human_profile, config.seed))
        return env.observation_space["human"].shape[0]
    finally:
        simulators.close()


def _record(config: RecordConfig) -> RecordSummary:
    summary = RecordSummary(root=Path(config.root))
    dataset = None
    try:
        dataset, manifest = _open_dataset(config, t_obs=_history_length(config))
        try:
            _record_episodes(config, dataset, manifest, summary)
        finally:
            with interrupts_deferred():
                _finish(dataset, manifest, config)
            summary.total_episodes = dataset.meta.total_episodes
    except BaseException:
        nothing_recorded = dataset is None or dataset.meta.total_episodes == 0
        if nothing_recorded and not config.resume and Path(config.root).exists():
            shutil.rmtree(config.root)  # leave no half-made folder that would block a rerun
        raise
    if config.push_to_hub:
        dataset.push_to_hub(tags=CARD_TAGS, license=CARD_LICENSE, **card_fields(manifest, dataset.meta.features))
    return summary


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ur5hrc-record", description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", nargs="+", required=True, help="one or more task ids, e.g. GuidedPlace-v0")
    parser.add_argument("--episodes", type=int, required=True, help="episodes to keep (all tasks together)")
    parser.add_argument("--root", type=Path, required=True, help="dataset directory (must not exist)")
    parser.add_argument("--repo-id", required=True, help="dataset id, e.g. local/ur5hrc_place")
    parser.add_argument(
        "--human-profile",
        default="nominal",
        help=f"{'|'.join(human_profiles())}|{MIXED_PROFILE} (mixed: one profile per episode, drawn from its seed)",
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the first attempt; attempt i uses seed + i")
    parser.add_argument("--image-size", type=int, default=128, help="square camera images of this many pixels")
    parser.add_argument("--video", action=argparse.BooleanOptionalAction, default=True, help="AV1 videos, else PNG")
    parser.add_argument("--resume", action="store_true", help="append to the dataset already in --root")
    parser.add_argument("--keep-failed", action="store_true", help="keep unsuccessful expert episodes too")
    parser.add_argument("--max-attempts", type=int, default=None, help="stop after this many episodes were run")
    parser.add_argument("--push-to-hub", action="store_true", help="upload the dataset and its card when done")
    parser.add_argument("--action-noise", type=float, default=0.0,
                        help="m: in physical interaction and on the approach to a grasp, execute the expert's position "
                             "set-point plus Gaussian noise of this std and record the expert's action (DART: shows "
                             "recoveries); default 0")
    parser.add_argument("--settle-steps", type=int, default=0,
                        help="expert steps still recorded after each success, so the data shows the robot stopping "
                             "at its goal (episodes otherwise end as the goal is reached); default 0")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    config = RecordConfig(
        tasks=args.task,
        episodes=args.episodes,
        root=args.root,
        repo_id=args.repo_id,
        human_profile=args.human_profile,
        seed=args.seed,
        image_size=args.image_size,
        video=args.video,
        resume=args.resume,
        keep_failed=args.keep_failed,
        max_attempts=args.max_attempts,
        push_to_hub=args.push_to_hub,
        action_noise=args.action_noise,
        settle_steps=args.settle_steps,
    )
    try:
        check_config(config)
    except (ValueError, OSError) as error:
        print(f"ur5hrc-record: error: {error}", file=sys.stderr)
        return 2
    try:
        summary = record(config)
    except KeyboardInterrupt as stop:
        signum = stop.signum if isinstance(stop, Interrupted) else signal.SIGINT
        kept = (f"{config.root} keeps every finished episode, --resume appends to it" if Path(config.root).exists()
                else "nothing was recorded")
        print(f"ur5hrc-record: interrupted ({signal.Signals(signum).name}); {kept}", file=sys.stderr)
        return 128 + signum  # the shell's code for a process ended by that signal
    except OSError as error:  # disk full, permissions: the environment's fault, not a bug to trace
        print(f"ur5hrc-record: error: {error}", file=sys.stderr)
        return 1
    print(
        f"kept {summary.kept} episodes ({summary.frames} frames, {summary.frames / max(summary.seconds, 1e-9):.1f} "
        f"frames/s), dropped {summary.dropped} unsuccessful; {summary.total_episodes} episodes in {summary.root}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
