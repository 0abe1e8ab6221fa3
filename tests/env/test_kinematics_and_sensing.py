"""MJCF kinematics vs the DH table, impedance compliance, and the F/T sensor, on the real MuJoCo model."""

import dataclasses

import mujoco
import numpy as np
import pytest

from lerobot_env_ur5hrc.human import PROFILES, ScriptedHuman
from lerobot_env_ur5hrc.kinematics import dh_flange_pose, matrix_to_rotvec, rotvec_to_matrix, tool_matrix
from lerobot_env_ur5hrc.sim import UR5Sim
from lerobot_env_ur5hrc.tasks.base import MODE_PHYSICAL, Q_SEED

STIFFNESS = UR5Sim(obs_window=1).controller.gains.stiffness


def test_mjcf_flange_pose_equals_dh_formula():
    sim = UR5Sim(obs_window=1)
    m, d = sim.model, sim.data
    flange = m.site("flange").id
    rng = np.random.default_rng(0)
    for _ in range(200):
        q = rng.uniform(-np.pi, np.pi, 6)
        d.qpos[:6] = q
        mujoco.mj_kinematics(m, d)
        pose = dh_flange_pose(q)
        assert np.abs(pose[:3, 3] - d.site_xpos[flange]).max() < 1e-6
        assert np.abs(pose[:3, :3] - d.site_xmat[flange].reshape(3, 3)).max() < 1e-6


def test_rotation_vector_round_trip_and_tool_down():
    rng = np.random.default_rng(1)
    for _ in range(100):
        r = rng.normal(size=3)
        r *= rng.uniform(0.0, 3.0) / np.linalg.norm(r)
        np.testing.assert_allclose(matrix_to_rotvec(rotvec_to_matrix(r)), r, atol=1e-9)
    np.testing.assert_allclose(tool_matrix(np.zeros(3)) @ [0, 0, 1], [0, 0, -1])  # tool z points down


def pushing_sim(force: float, noise: bool = False, joint_friction: bool = True):
    """The arm holding still at a tool-down pose, with a human that pushes the handle with a constant
    force (its latent point is 10 km away in the push direction, so the force sits at its limit)."""
    sim = UR5Sim(obs_window=50, ft_noise_std=(0.1, 0.005) if noise else (0.0, 0.0))
    if not joint_friction:
        sim.model.dof_frictionloss[:6] = 0.0
    profile = dataclasses.replace(PROFILES["nominal"], damping=0.0, max_force=force, force_noise=0.0)
    rng = np.random.default_rng(0)
    human = ScriptedHuman(profile, rng, np.array([1.0, 0.0, 0.3]))
    sim.reset(sim.solve_ik(np.array([0.5, 0.05, 0.2]), np.zeros(3), Q_SEED), rng, human)
    sim.settle()
    return sim, human


@pytest.mark.parametrize("direction", [(1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0), (0.6, 0.0, 0.8)])
def test_static_push_deflects_ee_by_force_over_stiffness(direction):
    """The controller's compliance law, on the arm without its joint friction."""
    force = 12.0
    sim, human = pushing_sim(force, joint_friction=False)
    rest = sim.ee_pos.copy()
    direction = np.asarray(direction)
    human.grab(sim.data.time, sim.handle_pos)
    human.move_to(sim.handle_pos + 1e4 * direction, speed_scale=1e9)
    sim.run_ticks(300)
    np.testing.assert_allclose(sim.ee_pos - rest, force / STIFFNESS * direction, atol=2e-4)
    assert np.linalg.norm(sim.ee_vel) < 1e-3


def test_joint_friction_takes_part_of_a_static_push():
    """With the gearboxes' friction the same push deflects the arm less: friction carries the rest."""
    deflections = []
    for joint_friction in (False, True):
        sim, human = pushing_sim(12.0, joint_friction=joint_friction)
        rest = sim.ee_pos.copy()
        human.grab(sim.data.time, sim.handle_pos)
        human.move_to(sim.handle_pos + np.array([1e4, 0.0, 0.0]), speed_scale=1e9)
        sim.run_ticks(300)
        deflections.append(sim.ee_pos[0] - rest[0])
    assert 0.0 < deflections[1] < 0.8 * deflections[0], deflections


def test_ft_reading_equals_applied_human_force_static():
    sim, human = pushing_sim(15.0, noise=True)
    human.grab(sim.data.time, sim.handle_pos)
    human.move_to(sim.handle_pos + 1e4 * np.array([0.3, -0.5, 0.8]), speed_scale=1e9)
    sim.run_ticks(300)
    rot = sim.data.site_xmat[sim.ft.site_id].reshape(3, 3)
    measured = (rot @ sim.force_history.window()[:, :3].T).T.mean(axis=0)  # 50 noisy samples
    assert np.abs(measured - human.force).max() < 0.1
    # The torque about the sensor origin is the moment of f_h at the handle.
    lever = sim.handle_pos - sim.data.site_xpos[sim.ft.site_id]
    torque = rot @ sim.force_history.window()[:, 3:].mean(axis=0)
    np.testing.assert_allclose(torque, np.cross(lever, human.force), atol=0.02)


def test_ft_is_tool_compensated_at_rest_and_saturates():
    sim, human = pushing_sim(400.0)
    window = sim.force_history.window()
    assert np.abs(window).max() < 1e-6  # gripper weight removed, no noise
    human.grab(sim.data.time, sim.handle_pos)
    human.move_to(sim.handle_pos + 1e4 * np.array([0.0, 0.0, -1.0]), speed_scale=1e9)
    sim.run_ticks(50)
    assert np.abs(sim.force_history.window()[:, :3]).max() == pytest.approx(300.0)


def test_ft_tracks_the_human_force_during_guidance(make_env):
    """During physical guidance (arm accelerating, payload-free) the compensated reading stays on f_h."""
    from lerobot_env_ur5hrc import make_expert

    env = make_env("PHRIObstacle", ft_noise=False)
    errors, forces = [], []
    for seed in range(2):
        obs, info = env.reset(seed=seed)
        expert = make_expert(env)
        while info["mode"] == MODE_PHYSICAL or not errors:
            obs, _, terminated, _, info = env.step(expert(obs))
            rot = env.unwrapped.sim.data.site_xmat[env.unwrapped.sim.ft.site_id].reshape(3, 3)
            if info["mode"] == MODE_PHYSICAL:
                errors.append(rot @ obs["force"][-1, :3] - info["f_h"])  # the last tick's reading and force
                forces.append(info["f_h"])
            assert not terminated or info["is_success"]
    rms = float(np.sqrt(np.mean(np.sum(np.square(errors), axis=1))))
    print(f"F/T vs f_h during guidance: RMS error {rms:.3f} N over {len(errors)} steps, "
          f"RMS |f_h| {np.sqrt(np.mean(np.sum(np.square(forces), axis=1))):.2f} N")
    assert rms < 0.5


def test_held_payload_weighs_on_the_ft_sensor(make_env, rollout):
    """The grasp weld carries the object, so its weight (0.1 kg) shows on the compensated reading."""
    env = make_env("RemoteHandover", ft_noise=False)
    obs, info = rollout(env, seed=3)[-1]
    sim = env.unwrapped.sim
    assert info["is_success"] and sim.held_object is not None
    rot = sim.data.site_xmat[sim.ft.site_id].reshape(3, 3)
    weight = rot @ obs["force"][-20:, :3].mean(axis=0)
    mass = sim.model.body_mass[sim.object_bodies[sim.held_object]]
    np.testing.assert_allclose(weight, [0.0, 0.0, -9.81 * mass], atol=0.15)
