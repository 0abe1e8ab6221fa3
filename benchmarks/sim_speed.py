"""Simulator speed (env steps/s, real-time factor, with and without two cameras) and expert success rates.

    OMP_NUM_THREADS=1 MUJOCO_GL=egl .venv/bin/python benchmarks/sim_speed.py --out sim_speed.json

Prints a table and the JSON. Goals (issue 2): >= 10x real time with two 128 px cameras, >= 40x without;
expert success >= 95 % per task over 100 seeds.
"""

import argparse
import json
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym  # noqa: E402
from tqdm import tqdm  # noqa: E402

import lerobot_env_ur5hrc  # noqa: E402
from lerobot_env_ur5hrc import PROFILES, TASKS, make_expert  # noqa: E402

ENV_STEP_SECONDS = 0.1


def measure_speed(task: str, render_cameras: bool, steps: int, image_size: int) -> dict:
    """Expert-driven steps (resets included, as in recording)."""
    env = gym.make(f"lerobot_env_ur5hrc/{task}-v0", render_cameras=render_cameras, image_size=image_size)
    expert = make_expert(env)
    obs, _ = env.reset(seed=0)
    expert.reset()
    seed = 0
    start, start_cpu = time.perf_counter(), time.process_time()
    for _ in tqdm(range(steps), desc=f"{task} cameras={render_cameras}", leave=False, mininterval=5):
        obs, _, terminated, truncated, _ = env.step(expert(obs))
        if terminated or truncated:
            seed += 1
            obs, _ = env.reset(seed=seed)
            expert.reset()
    wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
    env.close()
    # Wall time is what a user waits; CPU time is what this process got (the cores are shared).
    return {"steps_per_s": steps / wall, "real_time_factor": steps * ENV_STEP_SECONDS / wall,
            "real_time_factor_cpu_time": steps * ENV_STEP_SECONDS / cpu}


def success_rate(task: str, profile: str, episodes: int) -> float:
    env = gym.make(f"lerobot_env_ur5hrc/{task}-v0", render_cameras=False, human_profile=profile)
    expert = make_expert(env)
    successes = 0
    for seed in tqdm(range(episodes), desc=f"{task} {profile}", leave=False, mininterval=5):
        obs, _ = env.reset(seed=seed)
        expert.reset()
        terminated = truncated = False
        info = {}
        while not (terminated or truncated):
            obs, _, terminated, truncated, info = env.step(expert(obs))
        successes += bool(info["is_success"])
    env.close()
    return successes / episodes


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--speed-steps", type=int, default=400, help="env steps per speed measurement")
    parser.add_argument("--episodes", type=int, default=100, help="seeds per task for the nominal success rate")
    parser.add_argument("--profile-episodes", type=int, default=20, help="seeds per (task, other profile)")
    parser.add_argument("--image-size", type=int, default=128)
    parser.add_argument("--out", help="also write the JSON here")
    args = parser.parse_args()

    result = {"load_average_at_start": os.getloadavg()[0], "cpu_count": os.cpu_count(), "speed": {}, "success": {}}
    for task in TASKS:
        result["speed"][task] = {
            "state_only": measure_speed(task, False, args.speed_steps, args.image_size),
            f"two_cameras_{args.image_size}px": measure_speed(task, True, args.speed_steps, args.image_size),
        }
    for task in TASKS if args.episodes > 0 else ():
        result["success"][task] = {"nominal": success_rate(task, "nominal", args.episodes)}
        for profile in PROFILES:
            if profile != "nominal" and args.profile_episodes > 0:
                result["success"][task][profile] = success_rate(task, profile, args.profile_episodes)
    result["episodes"] = {"nominal": args.episodes, "other_profiles": args.profile_episodes}
    result["load_average_at_end"] = os.getloadavg()[0]

    print(f"{'task':16s} {'mode':22s} {'steps/s':>8s} {'x real time':>12s} {'x (cpu time)':>13s}")
    for task, modes in result["speed"].items():
        for mode, r in modes.items():
            print(f"{task:16s} {mode:22s} {r['steps_per_s']:8.0f} {r['real_time_factor']:12.1f}"
                  f" {r['real_time_factor_cpu_time']:13.1f}")
    print(f"\n{'task':16s} " + " ".join(f"{p:>12s}" for p in PROFILES))
    for task, rates in result["success"].items():
        print(f"{task:16s} " + " ".join(f"{100 * rates[p]:11.0f}%" if p in rates else f"{'-':>12s}" for p in PROFILES))
    text = json.dumps(result, indent=2)
    print(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
