"""Where the policy thinks B is: in PHRIObstacle's autonomous finish, the end point of each predicted action
chunk (the set-point chunk_size / 10 s ahead), relative to B, closed loop.

    python obstacle_goal_probe.py CHECKPOINT EPISODES
"""
import sys

import gymnasium as gym
import numpy as np
import torch

import lerobot_env_ur5hrc  # noqa: F401  (registers the gym ids)
from idagc_bench.policy_runner import PolicyRunner

torch.set_num_threads(1)
runner, episodes = PolicyRunner(sys.argv[1]), int(sys.argv[2])
AFTER = (1, 5, 10, 20)  # steps after the release
errors = {k: [] for k in AFTER}
for seed in range(100000, 100000 + episodes):
    env = gym.make("lerobot_env_ur5hrc/PHRIObstacle-v0", image_size=runner.image_size)
    obs, _ = env.reset(seed=seed)
    u, rules = env.unwrapped, env.unwrapped.task_rules
    runner.reset()
    sign, released_at, row = np.sign(rules.target[1]), None, []
    for step in range(env.spec.max_episode_steps):
        if released_at is not None and step - released_at in AFTER:
            chunk = runner.policy.predict_action_chunk(runner.policy_batch(obs, u.task))
            end = runner.postprocessor(chunk[:, -1]).cpu().numpy()[0, :3]
            err = 100 * (end - rules.target) * [1, sign, 1]
            errors[step - released_at].append(np.linalg.norm(err))
            row.append(f"+{step - released_at}: ({err[0]:+.1f}, {err[1]:+.1f}, {err[2]:+.1f})")
        action = runner(obs, u.task)
        obs, _, terminated, truncated, info = env.step(action)
        if rules.released and released_at is None:
            released_at = step
        if terminated or truncated:
            break
    print(f"seed {seed} {rules.kind:4s} success {info['is_success']!s:5s} chunk end - B, cm [x, y toward B, z]: "
          + "  ".join(row), flush=True)
for k in AFTER:
    e = np.array(errors[k])
    print(f"{k:2d} steps after the release: |chunk end - B| median {np.median(e):.1f} cm, within 3 cm "
          f"{(e < 3).sum()} of {len(e)}")
