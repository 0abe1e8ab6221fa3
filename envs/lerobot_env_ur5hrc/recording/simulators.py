"""Which simulator an episode runs in: task ids, the per-episode human profile, and cached env + expert."""

import gymnasium as gym
import numpy as np

from lerobot_env_ur5hrc import make_expert
from lerobot_env_ur5hrc.human import PROFILES

NAMESPACE = "lerobot_env_ur5hrc"
MIXED_PROFILE = "mixed"


def human_profiles() -> tuple[str, ...]:
    return tuple(PROFILES)


def task_name(task: str) -> str:
    """`lerobot_env_ur5hrc/GuidedPlace-v0` or `GuidedPlace-v0` -> `GuidedPlace-v0`."""
    return task.rsplit("/", 1)[-1]


def gym_id(task: str) -> str:
    """`GuidedPlace-v0` or `lerobot_env_ur5hrc/GuidedPlace-v0` -> the registered gym id."""
    full_id = f"{NAMESPACE}/{task_name(task)}"
    if full_id not in gym.registry:
        known = sorted(name.split("/", 1)[1] for name in gym.registry if name.startswith(f"{NAMESPACE}/"))
        raise ValueError(f"unknown task {task!r}; the simulator registers: {', '.join(known)}")
    return full_id


def profile_for_episode(option: str, seed: int) -> str:
    """The human profile of one episode: the option itself, or under 'mixed' one drawn from the seed."""
    profiles = human_profiles()
    if option == MIXED_PROFILE:
        return profiles[np.random.default_rng(seed).integers(len(profiles))]
    if option not in profiles:
        raise ValueError(f"unknown human profile {option!r}; choose one of {', '.join(profiles + (MIXED_PROFILE,))}")
    return option


class SimulatorPool:
    """One env and expert per (task, profile), built on first use and reused across episodes."""

    def __init__(self, image_size: int):
        self.image_size = image_size
        self._simulators: dict[tuple[str, str], tuple[gym.Env, object]] = {}

    def get(self, task: str, profile: str) -> tuple[gym.Env, object]:
        key = (gym_id(task), profile)
        if key not in self._simulators:
            env = gym.make(key[0], human_profile=profile, image_size=self.image_size)
            self._simulators[key] = (env, make_expert(env))
        return self._simulators[key]

    def close(self) -> None:
        for env, _ in self._simulators.values():
            env.close()
        self._simulators.clear()
