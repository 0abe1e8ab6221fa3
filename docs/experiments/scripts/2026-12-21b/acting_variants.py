"""Inference-only acting variants on one checkpoint, closed loop in-process, paired by env seed:

    python acting_variants.py CHECKPOINT TASK EPISODES OUT.json [VARIANT,...]

- baseline: the checkpoint's acting;
- restart: the temporal ensemble restarts whenever the acted mode changes (no set-point predicted in one
  mode is averaged into actions of the next);
- newest: the newest chunk's first step acts in every mode (no ensemble).
"""
import json
import sys

import gymnasium as gym
import numpy as np
import torch

import lerobot_env_ur5hrc  # noqa: F401  (registers the gym ids)
from idagc_bench.policy_runner import PolicyRunner

torch.set_num_threads(1)
checkpoint, task, episodes, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]


def runner_for(variant: str) -> PolicyRunner:
    runner = PolicyRunner(checkpoint)
    policy = runner.policy
    if variant == "restart":
        chunk_and_mode, held = policy._chunk_and_mode, {"mode": None}

        def restarting(batch):
            chunk, mode = chunk_and_mode(batch)
            if held["mode"] is not None and bool((mode != held["mode"]).any()):
                policy.ensembler.reset()
            held["mode"] = mode
            return chunk, mode

        policy._chunk_and_mode = restarting
        reset = policy.reset

        def full_reset():
            held["mode"] = None
            reset()

        policy.reset = full_reset
    elif variant == "newest":
        policy.acting.action = lambda ensembled, chunk, mode: chunk[:, 0]
    return runner


results = {}
for variant in (sys.argv[5].split(",") if len(sys.argv) > 5 else ("baseline", "restart", "newest")):
    runner, successes = runner_for(variant), []
    for seed in range(100000, 100000 + episodes):
        env = gym.make(f"lerobot_env_ur5hrc/{task}", image_size=runner.image_size)
        obs, _ = env.reset(seed=seed)
        runner.reset()
        for _ in range(env.spec.max_episode_steps):
            obs, _, terminated, truncated, info = env.step(runner(obs, env.unwrapped.task))
            if terminated or truncated:
                break
        successes.append(bool(info["is_success"]))
        env.close()
    results[variant] = successes
    print(f"{variant}: {100 * np.mean(successes):.0f} % of {episodes}", flush=True)
json.dump(results, open(out, "w"))
