"""One expert episode in the simulator, kept in memory as dataset frames without labels.

An episode is buffered whole before it is written: its labels need its later frames, and a failed
episode can then be dropped without touching the dataset.
"""

from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np

from ..tasks.base import MODE_PHYSICAL
from .features import CAMERA_KEYS, FUTURE_LENGTH, GOAL_KEY, GOAL_MASK_KEY, MODE_KEY, MODE_NAMES, PLAN_KEY


@dataclass
class Episode:
    instruction: str  # the first one; each frame's "task" holds the instruction in force at that frame
    frames: list[dict] = field(default_factory=list)
    success: bool = False
    # Frames whose window first holds samples after a change of the human's intent (privileged, sim only).
    intent_change_frames: list[int] = field(default_factory=list)

    @property
    def modes(self) -> list[int]:
        return sorted({int(frame[MODE_KEY][0]) for frame in self.frames})


def task_instruction(env: gym.Env) -> str:
    """The language instruction the env gives the policy for the current episode."""
    for name in ("task_description", "task"):
        value = getattr(env.unwrapped, name, None)
        if isinstance(value, str) and value:
            return value
    raise AttributeError(f"{env.spec.id if env.spec else env} has no `task_description` string attribute")


def collaboration_mode(info: dict) -> int:
    if "mode" not in info:
        raise KeyError(f"the env's info has no 'mode' (keys: {sorted(info)})")
    mode = int(info["mode"])
    if mode not in MODE_NAMES:
        raise ValueError(f"info['mode'] must be one of {sorted(MODE_NAMES)}, got {info['mode']!r}")
    return mode


def dataset_frame(observation: dict, info: dict, action: np.ndarray) -> dict:
    """The dataset frame of one policy step: what the policy saw, what the expert did, the mode and the goal."""
    frame = {key: np.array(observation["pixels"][key.rsplit(".", 1)[-1]], dtype=np.uint8) for key in CAMERA_KEYS}
    frame["observation.state"] = np.array(observation["agent_pos"], dtype=np.float32)
    for name in ("force", "motion", "human"):
        frame[f"observation.{name}"] = np.array(observation[name], dtype=np.float32)
    frame["action"] = np.array(action, dtype=np.float32)
    frame[MODE_KEY] = np.array([collaboration_mode(info)], dtype=np.int64)
    goal = np.asarray(info["scene_goal"], dtype=np.float32)
    known = bool(np.isfinite(goal).all())
    frame[GOAL_KEY] = goal if known else np.zeros(3, np.float32)
    frame[GOAL_MASK_KEY] = np.array([float(known)], dtype=np.float32)
    return frame


def run_episode(env: gym.Env, expert, seed: int, action_noise: float = 0.0, settle_steps: int = 0) -> Episode:
    """Roll the expert out from `env.reset(seed=seed)` until the episode terminates or is truncated.

    `action_noise` > 0 (metres) executes the expert's position set-point plus seeded Gaussian noise of that
    std during physical interaction, while the frame keeps the expert's own action (DART, Laskey et al.
    2017): the dataset then shows how the expert answers a human pulling on a robot that lags or leads
    their intent, the states a policy's own errors lead to. The same noise perturbs the expert's approach to
    an object it will grasp, to a slot it will place in, or to a goal it finishes at (`expert.approaching`):
    a policy that closes the gripper on time instead of where the object is, or that extrapolates its own
    motion instead of looking, then sees the expert correct. The descent, grasp and lowering stay
    noise-free: at 1 cm the noise makes most grasps miss.

    `settle_steps` > 0 goes on recording that many expert steps after a success (the env terminates on
    it): otherwise every demonstration ends in motion as the goal's radius is entered, and a policy never
    sees the expert stop at the goal.
    """
    observation, info = env.reset(seed=seed)
    expert.reset()
    rng = np.random.default_rng([seed, 1])  # its own stream: the noise never shifts the env's randomness
    episode = Episode(instruction=task_instruction(env))
    steps_after_success = None  # counts the settling steps once the episode succeeded
    while True:
        action = np.asarray(expert(observation), dtype=np.float32)
        frame = dataset_frame(observation, info, action)
        frame["task"] = task_instruction(env)  # the instruction in force now: a task may change it (WritingAssist)
        frame[PLAN_KEY] = env.unwrapped.human_plan(FUTURE_LENGTH)
        episode.frames.append(frame)
        executed = action.copy()
        if action_noise > 0 and (collaboration_mode(info) == MODE_PHYSICAL or getattr(expert, "approaching", False)):
            executed[:3] += rng.normal(0.0, action_noise, 3).astype(np.float32)
        observation, _, terminated, truncated, info = env.step(executed)
        if info.get("intent_changed"):
            episode.intent_change_frames.append(len(episode.frames))
        if steps_after_success is not None:
            steps_after_success += 1
            if steps_after_success >= settle_steps or truncated:
                return episode
        elif terminated or truncated:
            episode.success = bool(info["is_success"])
            if not (episode.success and settle_steps > 0):
                return episode
            steps_after_success = 0
