"""WritingAssist's last stage in closed loop: for episodes that reach the return instruction, where the
marker's tip ends against its slot, when the gripper opens, and whether the marker stands.

    python writing_return_trace.py CHECKPOINT EPISODES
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
    env = gym.make("lerobot_env_ur5hrc/WritingAssist-v0", image_size=runner.image_size)
    obs, _ = env.reset(seed=seed)
    u, rules = env.unwrapped, env.unwrapped.task_rules
    runner.reset()
    opened_at, returned_at, closest = None, None, np.inf
    for step in range(env.spec.max_episode_steps):
        action = runner(obs, u.task)
        obs, _, terminated, truncated, info = env.step(action)
        if rules.phase == "return":
            returned_at = returned_at if returned_at is not None else step
            tip = u.sim.marker_tip()
            closest = min(closest, float(np.linalg.norm(tip[:2] - rules.slot[:2])))
            if opened_at is None and action[6] < 0.5:
                opened_at = step
        if terminated or truncated:
            break
    if returned_at is None:
        print(f"seed {seed}: no return (phase {rules.phase}, stages {info['stages_reached']})")
        continue
    tip = u.sim.marker_tip()
    print(f"seed {seed}: return at step {returned_at}, gripper opened at {opened_at}, tip-slot xy closest "
          f"{100 * closest:.1f} cm, at the end {100 * np.linalg.norm(tip[:2] - rules.slot[:2]):.1f} cm, tip z "
          f"{100 * tip[2]:.1f} cm, upright {u.sim.marker_axis()[2]:.3f}, held {u.sim.held_object}, "
          f"success {info['is_success']}")
