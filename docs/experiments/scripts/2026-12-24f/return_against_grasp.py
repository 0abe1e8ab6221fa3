"""WritingAssist's return in closed loop against the state's last-grasp position: for each episode that
reaches the return instruction, where the TCP is against the remembered grasp and the marker's tip
against the slot, the marker's tilt and the EE's, when the gripper opens; the tip against the slot at the end.

    python return_against_grasp.py CHECKPOINT EPISODES

It reads the 16-D state of branch `grasp-memory` (agent_pos[13:16], the last grasp): run it on that branch.
"""
import sys

import gymnasium as gym
import numpy as np
import torch

import lerobot_env_ur5hrc  # noqa: F401  (registers the gym ids)
from idagc_bench.policy_runner import PolicyRunner

torch.set_num_threads(1)
runner, episodes = PolicyRunner(sys.argv[1]), int(sys.argv[2])


def cm(v) -> str:
    return "(" + ", ".join(f"{100 * x:+.1f}" for x in v) + ")"


for seed in range(100000, 100000 + episodes):
    env = gym.make("lerobot_env_ur5hrc/WritingAssist-v0", image_size=runner.image_size)
    obs, _ = env.reset(seed=seed)
    u, rules = env.unwrapped, env.unwrapped.task_rules
    runner.reset()
    at_open = None
    for step in range(env.spec.max_episode_steps):
        action = runner(obs, u.task)
        obs, _, terminated, truncated, info = env.step(action)
        if rules.phase == "return" and at_open is None and action[6] < 0.5:
            state = obs["agent_pos"]
            at_open = (step, state[7:10] - state[13:16], u.sim.marker_tip() - rules.slot, action[:3] - state[13:16],
                       np.degrees(np.arccos(np.clip(u.sim.marker_axis()[2], -1, 1))), np.degrees(state[10:12]))
        if terminated or truncated:
            break
    if at_open is None:
        print(f"seed {seed}: no release in the return (phase {rules.phase}, stages {info['stages_reached']})")
        continue
    step, tcp, tip, target, tilt, rot = at_open
    print(f"seed {seed}: opened at step {step}: TCP - grasp {cm(tcp)} cm, set-point - grasp {cm(target)} cm, "
          f"tip - slot {cm(tip)} cm, marker tilt {tilt:.1f} deg, EE rx ry ({rot[0]:+.1f}, {rot[1]:+.1f}) deg; end: tip - slot xy {cm((u.sim.marker_tip() - rules.slot)[:2])} cm, "
          f"upright {u.sim.marker_axis()[2]:.3f}, success {info['is_success']}", flush=True)
