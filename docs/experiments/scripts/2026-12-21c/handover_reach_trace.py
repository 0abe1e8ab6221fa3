"""RemoteHandover's first stage in closed loop: how near the TCP gets to the named object, and which
object it goes to, with the mode the policy predicts.

    python handover_reach_trace.py CHECKPOINT EPISODES
"""
import sys
from collections import Counter

import gymnasium as gym
import numpy as np
import torch

import lerobot_env_ur5hrc  # noqa: F401  (registers the gym ids)
from idagc_bench.policy_runner import PolicyRunner

torch.set_num_threads(1)
runner, episodes = PolicyRunner(sys.argv[1]), int(sys.argv[2])
for seed in range(100000, 100000 + episodes):
    env = gym.make("lerobot_env_ur5hrc/RemoteHandover-v0", image_size=runner.image_size)
    obs, _ = env.reset(seed=seed)
    u = env.unwrapped
    task, sim = u.task_rules, u.sim
    names = list(sim.object_names)
    runner.reset()
    closest, modes, nearest_object = np.inf, Counter(), Counter()
    for step in range(env.spec.max_episode_steps):
        action, mode = runner.act(obs, u.task, with_mode=True)
        modes[mode] += 1
        obs, _, terminated, truncated, info = env.step(action)
        if sim.held_object is None:
            closest = min(closest, float(np.linalg.norm(sim.ee_pos - sim.object_pos(task.target.name))))
            nearest_object[min(names, key=lambda n: np.linalg.norm(sim.ee_pos[:2] - sim.object_pos(n)[:2]))] += 1
        if terminated or truncated:
            break
    print(f"seed {seed} '{u.task}': success {info['is_success']}, stages {info['stages_reached']}, held "
          f"{sim.held_object}, closest to the named object {100 * closest:.1f} cm, end TCP - object "
          f"{np.round(100 * (sim.ee_pos - sim.object_pos(task.target.name)), 1)} cm, nearest object in xy "
          f"{dict(nearest_object)}, predicted modes {dict(modes)}", flush=True)
