"""Shared helpers for the simulator tests: env construction (closed afterwards) and rollouts."""

import gymnasium as gym
import pytest

import lerobot_env_ur5hrc  # noqa: F401  (registers the gym ids)
from lerobot_env_ur5hrc import make_expert

TASK_NAMES = ("PHRIObstacle", "RemoteHandover", "GuidedPlace")


@pytest.fixture
def make_env():
    envs = []

    def factory(task: str, **kwargs) -> gym.Env:
        kwargs.setdefault("render_cameras", False)
        env = gym.make(f"lerobot_env_ur5hrc/{task}-v0", **kwargs)
        envs.append(env)
        return env

    yield factory
    for env in envs:
        env.close()


def run_episode(env: gym.Env, seed: int, policy=None, max_steps: int | None = None) -> list[tuple[dict, dict]]:
    """(observation, info) after every step of one episode; the expert acts unless `policy` is given."""
    obs, info = env.reset(seed=seed)
    if policy is None:
        policy = make_expert(env)
        policy.reset()
    steps = []
    for _ in range(max_steps or env.spec.max_episode_steps):
        obs, _, terminated, truncated, info = env.step(policy(obs))
        steps.append((obs, info))
        if terminated or truncated:
            break
    return steps


@pytest.fixture
def rollout():
    return run_episode
