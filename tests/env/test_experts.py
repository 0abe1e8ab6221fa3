"""The scripted experts solve every task, and PHRIObstacle cannot be solved by ignoring the human."""

import numpy as np
import pytest

from lerobot_env_ur5hrc import PROFILES, make_expert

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
