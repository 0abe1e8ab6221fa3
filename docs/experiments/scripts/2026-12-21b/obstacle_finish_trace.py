"""PHRIObstacle's last stage in closed loop: after the human lets go, where the TCP goes relative to B.

    python obstacle_finish_trace.py CHECKPOINT EPISODES
"""
import sys

import gymnasium as gym
import numpy as np
import torch

import lerobot_env_ur5hrc  # noqa: F401  (registers the gym ids)
from idagc_bench.policy_runner import PolicyRunner

torch.set_num_threads(1)
runner, episodes = PolicyRunner(sys.argv[1]), int(sys.argv[2])
for seed in range(100000, 100000 + episodes):
    env = gym.make("lerobot_env_ur5hrc/PHRIObstacle-v0", image_size=runner.image_size)
    obs, _ = env.reset(seed=seed)
    u, rules = env.unwrapped, env.unwrapped.task_rules
    runner.reset()
    released_at, release_pos, closest = None, None, np.inf
    for step in range(env.spec.max_episode_steps):
        action = runner(obs, u.task)
        obs, _, terminated, truncated, info = env.step(action)
        if rules.released:
            if released_at is None:
                released_at, release_pos = step, u.sim.ee_pos.copy()
            closest = min(closest, float(np.linalg.norm(u.sim.ee_pos - rules.target)))
        if terminated or truncated:
            break
    off = 100 * (u.sim.ee_pos - rules.target)
    sign = np.sign(rules.target[1])
    if released_at is None:
        print(f"seed {seed} {rules.kind}: never released (stages {info['stages_reached']}), contact {u.sim.contact_obstacle}")
        continue
    rel = 100 * (release_pos - rules.target)
    print(f"seed {seed} {rules.kind:4s} |yB| {100 * abs(rules.target[1]):.1f}: released at {released_at}, "
          f"from B then ({rel[0]:+.1f}, {sign * rel[1]:+.1f}, {rel[2]:+.1f}) cm, end at step {step} "
          f"({off[0]:+.1f}, {sign * off[1]:+.1f}, {off[2]:+.1f}) cm [x, y toward B's side, z], "
          f"closest {100 * closest:.1f} cm, obstacle hit {u.sim.contact_obstacle}, success {info['is_success']}", flush=True)
