"""Scripted LIBERO episodes in two passes: physics only (the controller acts, the simulator states are saved),
then a replay that renders each saved state and writes a LeRobotDataset whose frames are what LeRobot's libero
env gives a policy in `lerobot-eval --env.type=libero`:

| key | shape | what |
|---|---|---|
| `observation.images.image` | (S, S, 3) uint8 | agent view, flipped as LiberoProcessorStep flips it |
| `observation.images.image2` | (S, S, 3) uint8 | wrist view, likewise |
| `observation.state` | (8,) | eef position, eef axis-angle, the two gripper joints |
| `action` | (7,) | OSC_POSE delta and gripper, as sent to the env |
| `task` | text | the task's language instruction |

Only successful episodes are kept.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from .controller import ControllerParams, PickPlaceController
from .sim import ACTION_NAMES, FPS, STATE_NAMES, PhysicsEnv, ReplayRenderer, TaskRef, max_steps, task_language


@dataclass
class Episode:
    task: TaskRef
    init_state: int
    success: bool
    steps: int
    states: np.ndarray  # (T, nstate): the simulator state before each action
    actions: np.ndarray  # (T, 7)
    seconds: float


def run_episode(env: PhysicsEnv, init_state: int, params: ControllerParams | None = None,
                limit: int | None = None) -> Episode:
    """One scripted episode, physics only, from the task's init state `init_state` (LeRobot's reset)."""
    start = time.perf_counter()
    env.reset(init_state)
    controller = PickPlaceController(env.problem, params)
    states, actions, success = [], [], False
    for _ in range(limit or max_steps(env.ref)):
        states.append(env.sim_state())
        action = np.clip(controller(), -1.0, 1.0)
        actions.append(action.astype(np.float32))
        _, success = env.step(action)
        if success:
            break
    return Episode(env.ref, init_state, success, len(actions), np.stack(states), np.stack(actions),
                   time.perf_counter() - start)


@dataclass
class ScreenResult:
    task: str
    language: str
    episodes: int
    successes: int
    mean_steps: float | None
    seconds: float
    error: str | None = None
    per_episode: list[dict] = field(default_factory=list)

    @property
    def rate(self) -> float:
        return self.successes / self.episodes if self.episodes else 0.0


def screen_task(ref: TaskRef, episodes: int, first_init_state: int = 0, params: ControllerParams | None = None,
                stop_after_failures: int | None = None) -> ScreenResult:
    """Up to `episodes` scripted episodes from init states first_init_state, +1, ...; stops early after
    `stop_after_failures` failures (the rest would not change whether the task passes a screen)."""
    start = time.perf_counter()
    try:
        env = PhysicsEnv(ref)
    except Exception as err:  # noqa: BLE001 - a task that does not build is a screening result
        return ScreenResult(str(ref), task_language(ref), 0, 0, None, time.perf_counter() - start, repr(err))
    results = []
    try:
        for k in range(episodes):
            try:
                ep = run_episode(env, first_init_state + k, params)
            except NotImplementedError as err:
                return ScreenResult(str(ref), task_language(ref), 0, 0, None, time.perf_counter() - start, str(err))
            results.append({"init_state": ep.init_state, "success": ep.success, "steps": ep.steps})
            if stop_after_failures and sum(not r["success"] for r in results) >= stop_after_failures:
                break
    finally:
        env.close()
    ok = [r["steps"] for r in results if r["success"]]
    return ScreenResult(str(ref), task_language(ref), len(results), len(ok), float(np.mean(ok)) if ok else None,
                        time.perf_counter() - start, per_episode=results)


def dataset_features(image_size: int, video: bool) -> dict:
    image = {"dtype": "video" if video else "image", "shape": (image_size, image_size, 3),
             "names": ["height", "width", "channels"]}
    return {
        "observation.images.image": dict(image),
        "observation.images.image2": dict(image),
        "observation.state": {"dtype": "float32", "shape": (len(STATE_NAMES),), "names": STATE_NAMES},
        "action": {"dtype": "float32", "shape": (len(ACTION_NAMES),), "names": ACTION_NAMES},
    }


@dataclass
class RecordSummary:
    root: str
    kept: dict[str, int] = field(default_factory=dict)
    attempts: dict[str, int] = field(default_factory=dict)
    frames: int = 0
    physics_seconds: float = 0.0
    render_seconds: float = 0.0


def record(tasks: list[TaskRef], episodes: int, root: Path, repo_id: str, image_size: int = 128,
           video: bool = True, first_init_state: int = 20, max_attempts: int | None = None,
           params: ControllerParams | None = None, render_workers: int = 1) -> RecordSummary:
    """`episodes` successful scripted episodes per task into a new LeRobotDataset at `root`. Episode k of a task
    starts from init state first_init_state + k (cycling through the task's 50), failures are skipped; LeRobot's
    eval uses init states 0, 1, ... so the default 20 keeps the first 20 for evaluation. `render_workers`
    processes render the replay (the frames do not depend on how many), written in episode order."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    from .sim import n_init_states

    root = Path(root)
    dataset = LeRobotDataset.create(repo_id, FPS, dataset_features(image_size, video), root=root,
                                    robot_type="panda", use_videos=video)
    summary = RecordSummary(str(root))
    # Spawned, not forked: a forked child would share the parent's MuJoCo and EGL state.
    pool = multiprocessing.get_context("spawn").Pool(render_workers) if render_workers > 1 else None
    try:
        for ref in tasks:
            language = task_language(ref)
            physics = PhysicsEnv(ref)
            kept_episodes: list[Episode] = []
            attempts, total = 0, n_init_states(ref)
            try:
                while len(kept_episodes) < episodes and attempts < (max_attempts or 2 * episodes):
                    ep = run_episode(physics, (first_init_state + attempts) % total, params)
                    attempts += 1
                    summary.physics_seconds += ep.seconds
                    if ep.success:
                        kept_episodes.append(ep)
            finally:
                physics.close()
            start = time.perf_counter()
            jobs = [(ref, image_size, ep.states) for ep in kept_episodes]
            rendered = pool.imap(render_episode, jobs) if pool else map(render_episode, jobs)
            for ep, frames in zip(kept_episodes, rendered, strict=True):
                for frame, action in zip(frames, ep.actions, strict=True):
                    dataset.add_frame({**frame, "action": action, "task": language})
                dataset.save_episode(parallel_encoding=False)
                summary.frames += ep.steps
            summary.render_seconds += time.perf_counter() - start
            summary.kept[str(ref)] = len(kept_episodes)
            summary.attempts[str(ref)] = attempts
    finally:
        if pool:
            pool.terminate()
        _close_renderer()
        dataset.finalize()
    (root / "meta" / "scripted_libero.json").write_text(json.dumps(
        {**asdict(summary), "first_init_state": first_init_state,
         "controller": asdict(params or ControllerParams())}, indent=2))
    return summary


def default_render_workers() -> int:
    """Every core: rendering is most of a recording's time, and nothing else runs beside it."""
    return len(os.sched_getaffinity(0))


_renderer: tuple[tuple[TaskRef, int], ReplayRenderer] | None = None  # this process's, kept across episodes


def render_episode(job: tuple[TaskRef, int, np.ndarray]) -> list[dict]:
    """The replayed frames of one episode's saved states; a process keeps its renderer while the task and size
    stay (making one takes seconds)."""
    global _renderer
    ref, size, states = job
    if _renderer is None or _renderer[0] != (ref, size):
        _close_renderer()
        _renderer = ((ref, size), ReplayRenderer(ref, size))
    return [_renderer[1].frame(state) for state in states]


def _close_renderer() -> None:
    global _renderer
    if _renderer is not None:
        _renderer[1].close()
        _renderer = None
