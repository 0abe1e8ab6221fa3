"""LeRobot's own LIBERO env, used two ways: physics only (the scripted pass) and rendering saved states (the
replay pass). Both go through `lerobot.envs.libero.LiberoEnv`, so an episode starts exactly as in
`lerobot-eval --env.type=libero` (the task's init state, then LeRobot's settle steps) and a replayed frame is
built by LeRobot's own code: `LiberoEnv._format_raw_obs` -> `preprocess_observation` -> `LiberoProcessorStep`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import INSTALL_HINT

try:
    from lerobot.envs import libero as lerobot_libero
    from lerobot.envs.utils import preprocess_observation
    from lerobot.processor import LiberoProcessorStep
    from libero.libero.envs.env_wrapper import ControlEnv
except ImportError as err:  # pragma: no cover - depends on the optional install
    raise ImportError(f"{INSTALL_HINT} ({err})") from err

CAMERAS = "agentview_image,robot0_eye_in_hand_image"  # LeRobot's default: image (agent view), image2 (wrist)
STATE_NAMES = ["eef_x", "eef_y", "eef_z", "eef_ax", "eef_ay", "eef_az", "gripper_q0", "gripper_q1"]
ACTION_NAMES = ["dx", "dy", "dz", "drx", "dry", "drz", "gripper"]
FPS = 20  # LeRobot's LiberoEnv default (robosuite's control_freq)


@dataclass(frozen=True)
class TaskRef:
    suite: str
    task_id: int

    def __str__(self) -> str:
        return f"{self.suite}:{self.task_id}"

    @classmethod
    def parse(cls, text: str) -> "TaskRef":
        suite, _, tid = text.partition(":")
        if not tid.isdigit():
            raise ValueError(f"a task is SUITE:ID, e.g. libero_90:46, got {text!r}")
        return cls(suite, int(tid))


_SUITES: dict[str, Any] = {}


def suite(name: str):
    if name not in _SUITES:
        _SUITES[name] = lerobot_libero._get_suite(name)
    return _SUITES[name]


def task_language(ref: TaskRef) -> str:
    return suite(ref.suite).get_task(ref.task_id).language


def max_steps(ref: TaskRef) -> int:
    return lerobot_libero.TASK_SUITE_MAX_STEPS.get(ref.suite, 500)


def n_init_states(ref: TaskRef) -> int:
    return len(lerobot_libero.get_task_init_states(suite(ref.suite), ref.task_id))


def _lerobot_env(ref: TaskRef, size: int, cameras: str = CAMERAS) -> "lerobot_libero.LiberoEnv":
    return lerobot_libero.LiberoEnv(
        task_suite=suite(ref.suite), task_id=ref.task_id, task_suite_name=ref.suite, camera_name=cameras,
        obs_type="pixels_agent_pos", observation_height=size, observation_width=size, control_freq=FPS,
    )


class PhysicsEnv:
    """LeRobot's LiberoEnv whose inner LIBERO env has no renderer and no camera observables (about 15x faster
    per step on CPU); reset and step are LeRobot's. `problem` is the robosuite task env (privileged state)."""

    def __init__(self, ref: TaskRef):
        self.ref = ref
        self.env = _lerobot_env(ref, size=8)
        self.env.camera_name = []  # _format_raw_obs then returns no pixels
        self.env._env = ControlEnv(
            bddl_file_name=self.env._task_bddl_file, use_camera_obs=False, has_renderer=False,
            has_offscreen_renderer=False, camera_names=[], control_freq=FPS, hard_reset=True,
        )
        self.env._env.reset()

    @property
    def problem(self):
        return self.env._env.env

    def reset(self, init_state_index: int, seed: int = 0) -> dict:
        self.env.init_state_id = init_state_index
        obs, _ = self.env.reset(seed=seed)
        return obs

    def sim_state(self) -> np.ndarray:
        return self.env._env.get_sim_state().copy()

    def step(self, action: np.ndarray) -> tuple[dict, bool]:
        obs, _, terminated, _, info = self.env.step(np.asarray(action, dtype=np.float64))
        return obs, bool(info["is_success"])

    def close(self) -> None:
        self.env.close()


class ReplayRenderer:
    """Renders saved simulator states with LeRobot's LiberoEnv (cameras at `size` px) and turns each into the
    observation a policy gets in `lerobot-eval`: images flipped by LiberoProcessorStep, the 8-D state."""

    def __init__(self, ref: TaskRef, size: int):
        self.env = _lerobot_env(ref, size=size)
        self.env._ensure_env()
        self._processor = LiberoProcessorStep()

    def frame(self, state: np.ndarray) -> dict[str, np.ndarray]:
        raw = self.env._env.regenerate_obs_from_state(state)
        obs = self.env._format_raw_obs(raw)
        batched = _batch(obs)
        policy_obs = self._processor._process_observation(preprocess_observation(batched))
        out = {}
        for key, value in policy_obs.items():
            array = value[0].numpy()
            if key.startswith("observation.images."):
                array = np.ascontiguousarray((array.transpose(1, 2, 0) * 255.0).round().astype(np.uint8))
            out[key] = array.astype(np.float32) if array.dtype == np.float64 else array
        return out

    def close(self) -> None:
        self.env.close()


def _batch(obs):
    if isinstance(obs, dict):
        return {k: _batch(v) for k, v in obs.items()}
    return np.asarray(obs)[None]
