"""Run by test_libero_env.py with .venv-libero's Python: LeRobot's libero env, built as lerobot-eval builds it,
stepped a few times offline; the policy-facing features; the recorder's replay equal to the env's frames,
rendered in one process or split across two."""

import json
import os
import sys

for key, value in (("MUJOCO_GL", "egl"), ("HF_HUB_OFFLINE", "1"), ("OMP_NUM_THREADS", "1")):
    os.environ.setdefault(key, value)

import numpy as np  # noqa: E402

SIZE = 32
SUITE, TASK_ID = "libero_90", 46  # pick up the alphabet soup and put it in the basket


def main() -> None:
    # Imported here, not above: the spawned render processes import this module again and need none of it.
    import torch
    from lerobot.envs.configs import LiberoEnv
    from lerobot.envs.factory import make_env_pre_post_processors
    from lerobot.envs.utils import preprocess_observation
    from libero.libero import config_file, get_assets_path

    out = {"config_file": config_file, "assets": get_assets_path()}
    cfg = LiberoEnv(task=SUITE, task_ids=[TASK_ID], observation_height=SIZE, observation_width=SIZE)
    vec = cfg.create_envs(n_envs=1, use_async_envs=False)[SUITE][TASK_ID]
    env_pre, _ = make_env_pre_post_processors(cfg, policy_cfg=None)
    obs, _ = vec.reset(seed=0)
    inner = vec.envs[0]
    reset_state = inner._env.get_sim_state().copy()
    for _ in range(3):
        obs, _, terminated, truncated, info = vec.step(np.array([[0, 0, 0, 0, 0, 0, -1]], dtype=np.float32))
    policy_obs = preprocess_observation(obs)
    policy_obs["task"] = list(vec.call("task_description"))
    policy_obs = env_pre(policy_obs)
    out["task"] = policy_obs["task"]
    out["features"] = {k: list(v.shape) for k, v in policy_obs.items() if isinstance(v, torch.Tensor)}
    out["success"] = bool(info["is_success"][0])
    out["state_finite"] = bool(torch.isfinite(policy_obs["observation.state"]).all())

    # The recorder's two passes against the env: the physics-only reset reaches the same simulator state, and
    # the replay renders a saved state into the frame the env gave the policy. Not bit for bit: robosuite's
    # step observes the kinematics of its last physics substep's start (2 ms stale), the replay those of the
    # state itself, so edges of moving parts differ by a pixel here and there.
    from idagc_bench.libero.sim import PhysicsEnv, ReplayRenderer, TaskRef

    state = inner._env.get_sim_state().copy()
    renderer = ReplayRenderer(TaskRef(SUITE, TASK_ID), SIZE)
    frame = renderer.frame(state)
    diffs = [np.abs(frame[k].astype(int) - (policy_obs[k][0].permute(1, 2, 0).numpy() * 255).round().astype(int))
             for k in ("observation.images.image", "observation.images.image2")]
    out["replay_pixel_diff_max"] = int(max(d.max() for d in diffs))
    out["replay_pixel_diff_mean"] = float(np.mean([d.mean() for d in diffs]))
    state_diff = frame["observation.state"] - policy_obs["observation.state"][0].numpy()
    out["replay_state_diff"] = float(np.abs(state_diff).max())
    physics = PhysicsEnv(TaskRef(SUITE, TASK_ID))
    physics.reset(0)
    out["physics_reset_diff"] = float(np.abs(physics.sim_state() - reset_state).max())

    # The replay split across spawned render processes, as `record --render-workers 2` splits it: each
    # episode's frames the same as this process's renderer gives, in episode order.
    import multiprocessing

    from idagc_bench.libero.record import render_episode

    jobs = []
    for init_state in (0, 1):
        physics.reset(init_state)
        states = []
        for _ in range(3):
            states.append(physics.sim_state())
            physics.step(np.array([0.5, 0, 0, 0, 0, 0, -1], dtype=np.float32))
        jobs.append((TaskRef(SUITE, TASK_ID), SIZE, np.stack(states)))
    physics.close()
    alone = [[renderer.frame(state) for state in states] for _, _, states in jobs]
    renderer.close()
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        split = list(pool.imap(render_episode, jobs))
    out["workers_frames_equal"] = all(
        np.array_equal(a[k], b[k]) for ep_a, ep_b in zip(alone, split, strict=True)
        for a, b in zip(ep_a, ep_b, strict=True) for k in a)
    out["workers_episodes_differ"] = not np.array_equal(alone[0][-1]["observation.images.image"],
                                                        alone[1][-1]["observation.images.image"])
    vec.close()
    print("RESULT " + json.dumps(out))


if __name__ == "__main__":
    sys.exit(main())
