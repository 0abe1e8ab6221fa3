"""10k random-action steps: no NaN, and the controller's force and joint-speed limits always hold."""

import numpy as np

from lerobot_env_ur5hrc.controller import JOINT_SPEED_LIMIT
from lerobot_env_ur5hrc.ft_sensor import FORCE_RANGE, TORQUE_RANGE

STEPS_PER_TASK = {"PHRIObstacle": 3000, "RemoteHandover": 3500, "GuidedPlace": 3500}  # 10k in all


def test_ten_thousand_random_steps_stay_finite_and_within_limits(make_env):
    peak_speed, peak_force = 0.0, 0.0
    for task, n_steps in STEPS_PER_TASK.items():
        env = make_env(task, human_profile="aggressive")
        gains = env.unwrapped.sim.controller.gains
        env.action_space.seed(0)
        env.reset(seed=0)
        for _ in range(n_steps):
            obs, _, terminated, truncated, info = env.step(env.action_space.sample())
            qvel = env.unwrapped.sim.data.qvel[:6]
            for key in ("agent_pos", "force", "motion", "human"):
                assert np.isfinite(obs[key]).all(), key
            assert np.abs(obs["force"][:, :3]).max() <= FORCE_RANGE and np.abs(obs["force"][:, 3:]).max() <= TORQUE_RANGE
            assert np.linalg.norm(info["f_r"]) <= gains.max_force + 1e-3
            assert np.abs(qvel).max() < JOINT_SPEED_LIMIT
            peak_speed = max(peak_speed, float(np.abs(qvel).max()))
            peak_force = max(peak_force, float(np.linalg.norm(info["f_r"])))
            if terminated or truncated:
                env.reset()
    print(f"peak joint speed {np.degrees(peak_speed):.0f} deg/s, peak controller force {peak_force:.1f} N")
