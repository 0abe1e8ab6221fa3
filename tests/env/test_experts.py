"""The scripted experts solve every task, and PHRIObstacle cannot be solved by ignoring the human."""

import numpy as np
import pytest

from lerobot_env_ur5hrc import PROFILES, make_expert
from lerobot_env_ur5hrc.tasks.base import OBJECT_AREA

TASK_NAMES = ("PHRIObstacle", "RemoteHandover", "GuidedPlace")


@pytest.mark.parametrize("task", TASK_NAMES)
def test_expert_succeeds_with_a_nominal_human(task, make_env, rollout):
    env = make_env(task)
    for seed in range(3):
        steps = rollout(env, seed=seed)
        assert steps[-1][1]["is_success"], (task, seed, len(steps))
        assert not any(info["contact_obstacle"] for _, info in steps)


@pytest.mark.parametrize("profile", sorted(set(PROFILES) - {"nominal"}))
def test_expert_succeeds_with_every_human_profile(profile, make_env, rollout):
    for task in ("PHRIObstacle", "GuidedPlace"):
        steps = rollout(make_env(task, human_profile=profile), seed=7)
        assert steps[-1][1]["is_success"], (task, profile, len(steps))


def test_expert_uses_all_three_modes_in_guided_place(make_env, rollout):
    modes = [info["mode"] for _, info in rollout(make_env("GuidedPlace"), seed=1)]
    first = {mode: modes.index(mode) for mode in (0, 1, 2)}
    assert first[1] == 0 and first[1] < first[2] < first[0]  # remote, then physical, then autonomous


@pytest.mark.parametrize("profile", ["nominal", "aggressive"])
def test_a_robot_that_ignores_the_human_hits_the_obstacle(profile, make_env, rollout):
    """Stiff tracking of the straight shared path: the human's force limit cannot pull it clear."""
    env = make_env("PHRIObstacle", human_profile=profile)
    for seed in range(4):
        env.reset(seed=seed)
        rules = env.unwrapped.task_rules
        path = iter(np.linspace(rules.start, rules.target, 60))

        def straight(obs, path=path, end=rules.target):
            return np.concatenate([next(path, end), np.zeros(4)]).astype(np.float32)

        steps = rollout(env, seed=seed, policy=straight)
        assert steps[-1][1]["contact_obstacle"] and not steps[-1][1]["is_success"], (profile, seed)


def test_make_expert_rejects_an_unknown_task(make_env):
    env = make_env("GuidedPlace")
    env.unwrapped.task_name = "Juggle"
    with pytest.raises(ValueError, match="GuidedPlace"):
        make_expert(env)


@pytest.mark.parametrize("task", TASK_NAMES)
def test_reward_counts_the_stages_an_expert_passes_in_order(task, make_env):
    env = make_env(task)
    stages = env.unwrapped.task_rules.stages
    obs, _ = env.reset(seed=2)
    expert = make_expert(env)
    expert.reset()
    rewards, reached = [], []
    for _ in range(env.spec.max_episode_steps):
        obs, reward, terminated, truncated, info = env.step(expert(obs))
        rewards.append(reward)
        reached.append(info["stages_reached"])
        if terminated or truncated:
            break
    assert info["is_success"] and rewards[-1] == 1.0
    assert all(b >= a for a, b in zip(rewards, rewards[1:]))  # a stage once reached stays counted
    assert set(range(1, len(stages) + 1)) <= set(reached), reached  # every stage seen on the way
    assert rewards == [n / len(stages) for n in reached]


@pytest.mark.parametrize("task", ["RemoteHandover", "GuidedPlace"])
def test_a_robot_that_holds_still_reaches_no_stage(task, make_env, rollout):
    env = make_env(task)
    obs, _ = env.reset(seed=0)
    still = np.concatenate([obs["agent_pos"][7:13], [0.0]]).astype(np.float32)  # start pose, gripper open
    steps = rollout(env, seed=0, policy=lambda obs: still, max_steps=40)
    assert [info["stages_reached"] for _, info in steps] == [0] * 40


@pytest.mark.parametrize("task", ["RemoteHandover", "GuidedPlace"])
def test_the_hand_points_at_the_named_object_until_the_robot_holds_it(task, make_env, rollout):
    env = make_env(task)
    env.reset(seed=3)
    rules = env.unwrapped.task_rules
    pointed = rules.pointing.copy()
    assert np.linalg.norm(pointed[:2] - env.unwrapped.sim.object_pos(rules.target.name)[:2]) < 1e-6
    obs, _ = env.reset(seed=3)
    still = np.concatenate([obs["agent_pos"][7:13], [0.0]]).astype(np.float32)
    rollout(env, seed=3, policy=lambda obs: still, max_steps=120)  # 12 s of a robot that never grasps
    assert np.linalg.norm(rules.human.hand_pos - pointed) < 0.03
    steps = rollout(env, seed=3)  # the expert: once it holds the object the hand leaves for the handover
    assert steps[-1][1]["is_success"]
    assert np.linalg.norm(rules.human.hand_pos - pointed) > 0.05


def test_the_expert_reaches_under_the_pointing_hand(make_env):
    """Its first moves head where the hand is (kept inside the object area), not for the object it knows."""
    env = make_env("RemoteHandover")
    obs, _ = env.reset(seed=3)  # a layout where the hand and the object lie in different directions
    expert = make_expert(env)
    expert.reset()
    sim, rules = env.unwrapped.sim, env.unwrapped.task_rules
    action = expert(obs)
    under_hand = np.clip(rules.human.hand_pos[:2], *OBJECT_AREA)
    to_hand, to_object = under_hand - sim.ee_pos[:2], sim.object_pos(rules.target.name)[:2] - sim.ee_pos[:2]
    step = action[:2] - sim.ee_pos[:2]
    assert step @ to_hand / np.linalg.norm(to_hand) > 0.9 * np.linalg.norm(step)
    assert np.linalg.norm(to_hand / np.linalg.norm(to_hand) - to_object / np.linalg.norm(to_object)) > 0.5
    assert action[5] == 0.0  # the grasp yaw comes once above the object
