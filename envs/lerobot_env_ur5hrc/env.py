"""The gymnasium environment: one env step = one 10 Hz policy step = 10 controller ticks.

Action (7,) float32: [x, y, z, rx, ry, rz, gripper] = TCP target position (m, base
frame), target orientation as a rotation vector relative to tool-down (rad, base
axes), gripper command (0 open .. 1 closed). Out-of-range values are clipped to
`action_space` and the position additionally to a horizontal radius of
[0.28, 0.75] m from the base axis (the reachable annulus); a wrong shape or a
non-finite value raises ValueError.

Observation (dict, data contract): `agent_pos` (13,), `force`/`motion`/`human`
(obs_window, 6) 100 Hz histories, and `pixels` {front, wrist} (H, W, 3) uint8
unless render_cameras=False (then the key is absent from the space too).
"""

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .ft_sensor import FORCE_RANGE, TORQUE_RANGE
from .human import get_profile
from .rendering import CameraRenderer
from .sim import CONTROL_DT, TICKS_PER_STEP, UR5Sim
from .tasks import make_task

CAMERAS = ("front", "wrist")
ACTION_LOW = np.array([0.20, -0.65, 0.0, -0.5, -0.5, -np.pi / 2, 0.0], dtype=np.float32)
ACTION_HIGH = np.array([0.80, 0.65, 0.55, 0.5, 0.5, np.pi / 2, 1.0], dtype=np.float32)
REACH = (0.28, 0.75)  # m, horizontal distance of reachable TCP targets from the base axis


class UR5HRCEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        task: str = "GuidedPlace",
        human_profile: str = "nominal",
        image_size: int = 128,
        obs_window: int = 50,
        render_cameras: bool = True,
        render_mode: str = "rgb_array",
        ft_noise: bool = True,
        task_options: dict | None = None,
    ):
        if render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}, got {render_mode!r}")
        # numpy integers (a size read from an array or a config) are ints too; a bool is not a size.
        if isinstance(image_size, bool) or not isinstance(image_size, (int, np.integer)) or image_size < 16:
            raise ValueError(f"image_size must be an int >= 16, got {image_size!r}")
        image_size = int(image_size)
        if not isinstance(obs_window, int) or obs_window < 2:
            raise ValueError(f"obs_window (T_obs, 100 Hz samples per history) must be an int >= 2, got {obs_window!r}")
        self.task_name = task
        self._task = make_task(task, task_options)  # e.g. WritingAssist's {"letters": "K"}
        self.profile = get_profile(human_profile)
        self.render_mode = render_mode
        self.render_cameras = render_cameras
        self.image_size = image_size
        self.sim = UR5Sim(obs_window, ft_noise_std=(0.1, 0.005) if ft_noise else (0.0, 0.0))
        self._renderer: CameraRenderer | None = None

        window = (obs_window, 6)
        ft_limit = np.array([FORCE_RANGE] * 3 + [TORQUE_RANGE] * 3, dtype=np.float32)
        observation = {
            "agent_pos": spaces.Box(-np.inf, np.inf, (13,), np.float32),
            "force": spaces.Box(np.broadcast_to(-ft_limit, window), np.broadcast_to(ft_limit, window), window, np.float32),
            "motion": spaces.Box(-np.inf, np.inf, window, np.float32),
            "human": spaces.Box(-np.inf, np.inf, window, np.float32),
        }
        if render_cameras:
            image = spaces.Box(0, 255, (image_size, image_size, 3), np.uint8)
            observation["pixels"] = spaces.Dict({cam: image for cam in CAMERAS})
        self.observation_space = spaces.Dict(observation)
        self.action_space = spaces.Box(ACTION_LOW, ACTION_HIGH, dtype=np.float32)
        self.task = ""  # the language instruction of the current episode (LeRobot reads `task`)
        self._last_front: np.ndarray | None = None
        self._stages_reached = 0  # the task's stages reached so far this episode (the reward's numerator)
        self._was_reset = False  # the task builds its scene and human in reset(): step() needs them

    # ------------------------------------------------------------------ API
    @property
    def task_description(self) -> str:
        return self.task

    @property
    def task_rules(self):
        """The current task object (privileged state for experts and tests)."""
        return self._task

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._task.reset(self.sim, self.np_random, self.profile)
        self.task = self._task.instruction
        self._stages_reached = 0
        self._was_reset = True
        return self._observation(), self._info(intent_changed=False)

    def step(self, action):
        if not self._was_reset:
            raise RuntimeError("call reset() before step(): the episode's scene and human are made in reset()")
        target = self._check_action(action)
        self.sim.set_target(target[:3], target[3:6], target[6])
        t_before = self.sim.data.time
        self.sim.run_ticks(TICKS_PER_STEP)
        self._task.update(self.sim)
        self.task = self._task.instruction  # a task may speak a new instruction mid-episode (WritingAssist)
        t_now = self.sim.data.time
        intent_changed = any(t_before < tc <= t_now for tc in self._task.human.intent_change_times)
        success = self._task.is_success(self.sim)
        terminated = success or self._task.is_failure(self.sim)
        stages = self._task.stages
        now = len(stages) if success else self._task.stages_done(self.sim)
        self._stages_reached = max(self._stages_reached, now)
        info = self._info(intent_changed, success)
        return self._observation(), self._stages_reached / len(stages), terminated, False, info

    def human_plan(self, horizon: int) -> np.ndarray:
        """(horizon, 3) of the scripted human's plan for the next 10 ms steps as of now (privileged, sim only):
        what it intends for its hand (the handle when coupled), tremor included; redirects it has not yet
        made are not in it. The recorder stores it so that an oracle bounds what intent prediction can reach."""
        human, now = self._task.human, self.sim.data.time
        # A history sample holds the hand of the tick before it: the k-th future sample is intended(now + (k-1) dt).
        return np.array([human.intended(now + k * CONTROL_DT)[0] for k in range(horizon)], np.float32)

    def render(self) -> np.ndarray:
        if self.render_cameras and self._last_front is not None:
            return self._last_front.copy()
        return self._cameras().render(self.sim.data, "front")

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # ------------------------------------------------------------------ helpers
    def _check_action(self, action) -> np.ndarray:
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (7,):
            raise ValueError(f"action must have shape (7,) = [x, y, z, rx, ry, rz, gripper], got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action must be finite, got {a.tolist()}")
        a = np.clip(a, ACTION_LOW, ACTION_HIGH)
        radius = np.hypot(a[0], a[1])
        clipped = np.clip(radius, *REACH)
        a[:2] *= clipped / max(radius, 1e-9)
        return a

    def _cameras(self) -> CameraRenderer:
        if self._renderer is None:
            self._renderer = CameraRenderer(self.sim.model, self.image_size, self.image_size)
        return self._renderer

    def _observation(self) -> dict:
        sim = self.sim
        obs = {
            "agent_pos": sim.agent_pos(),
            "force": sim.force_history.window(),
            "motion": sim.motion_history.window(),
            "human": sim.human_history.window(),
        }
        if self.render_cameras:
            renderer = self._cameras()
            obs["pixels"] = {cam: renderer.render(sim.data, cam) for cam in CAMERAS}
            self._last_front = obs["pixels"]["front"]
        return obs

    def _info(self, intent_changed: bool, success: bool = False) -> dict:
        sim, human = self.sim, self._task.human
        trace = sim.tick_trace.astype(np.float32)  # the step's controller ticks (NaN after reset)
        goal = self._task.scene_goal(sim)
        return {
            "is_success": bool(success),
            "stages_reached": int(self._stages_reached),
            "mode": int(self._task.mode),
            "f_h": human.force.astype(np.float32),
            "f_r": sim.robot_force().astype(np.float32),
            "ee_pos": sim.ee_pos.astype(np.float32),
            "ee_vel": sim.ee_vel.astype(np.float32),
            "hand_pos": human.hand_pos.astype(np.float32),
            "human_goal": human.goal.astype(np.float32),
            "scene_goal": np.full(3, np.nan, np.float32) if goal is None else np.asarray(goal, np.float32),
            "intent_changed": bool(intent_changed),
            "contact_obstacle": bool(sim.contact_obstacle),
            "time": float(sim.data.time),
            "f_h_ticks": trace[:, 0:3],
            "f_r_ticks": trace[:, 3:6],
            "ee_pos_ticks": trace[:, 6:9],
            **self._task.extra_info(sim),
        }

