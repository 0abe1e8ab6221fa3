"""Where the policy first closes the gripper, relative to the object it has to grasp first (WritingAssist:
the marker; RemoteHandover: the named object), and whether the grasp held.

    python first_grasp_trace.py CHECKPOINT TASK EPISODES     # TASK: WritingAssist-v0 or RemoteHandover-v0
"""
import sys

import gymnasium as gym
import numpy as np
import torch

import lerobot_env_ur5hrc  # noqa: F401  (registers the gym ids)
from idagc_bench.policy_runner import PolicyRunner
from lerobot_env_ur5hrc.sim import MARKER

CLOSE = 0.5  # gripper command above which the gripper is closing
torch.set_num_threads(1)
runner, task_id, episodes = PolicyRunner(sys.argv[1]), sys.argv[2], int(sys.argv[3])
offsets = []
for seed in range(100000, 100000 + episodes):
    env = gym.make(f"lerobot_env_ur5hrc/{task_id}", image_size=runner.image_size)
    obs, _ = env.reset(seed=seed)
    u = env.unwrapped
    sim = u.sim
    target = MARKER if task_id.startswith("Writing") else u.task_rules.target.name
    runner.reset()
    closed_at = None
    for step in range(env.spec.max_episode_steps):
        action = runner(obs, u.task)
        if closed_at is None and action[-1] > CLOSE:
            closed_at, offset = step, 100 * (sim.ee_pos - sim.object_pos(target))
        obs, _, terminated, truncated, _ = env.step(action)
        if closed_at is not None and step >= closed_at + 15 or terminated or truncated:
            break
    if closed_at is None:
        print(f"seed {seed}: never closed", flush=True)
        continue
    offsets.append(offset)
    print(f"seed {seed}: closed at step {closed_at}, TCP - object {np.round(offset, 1)} cm, held "
          f"{sim.held_object == target}", flush=True)
off = np.array(offsets)
print(f"mean |offset| (x, y, z) cm: {np.round(np.abs(off).mean(0), 1)}, mean offset {np.round(off.mean(0), 1)}")
