"""PHRIObstacle's goal B lies well inside both camera views, so finishing to it after the human lets go is
a matter of seeing the magenta marker, not of a marker cut off at the image border; and the obstacle,
on the shorter path this gives, still keeps clear of the arm at both ends of the path."""

import mujoco
import numpy as np
import pytest

from lerobot_env_ur5hrc import PROFILES
from lerobot_env_ur5hrc.tasks.base import Q_SEED
from lerobot_env_ur5hrc.tasks.phri_obstacle import CLEARANCE

IMAGE_SIZE = 64
MARGIN_PX = 12  # the marker's centre at least this far from every border of the 64 px front image
SEEDS = range(40)


def project(sim, camera: str, point: np.ndarray, size: int = IMAGE_SIZE) -> tuple[float, float]:
    """(column, row) of a world point in a square `size` px image of `camera` (pinhole, fovy)."""
    model, data = sim.model, sim.data
    cam = model.camera(camera).id
    local = data.cam_xmat[cam].reshape(3, 3).T @ (point - data.cam_xpos[cam])  # camera looks along -z
    assert local[2] < 0, "behind the camera"
    focal = size / 2 / np.tan(np.radians(model.cam_fovy[cam]) / 2)
    return size / 2 + focal * local[0] / -local[2], size / 2 - focal * local[1] / -local[2]


def marker_pixels(env, camera: str) -> np.ndarray:
    """Where the goal marker changes `camera`'s image (it is rendered with and without the marker)."""
    sim, cams = env.unwrapped.sim, env.unwrapped._cameras()
    model, data = sim.model, sim.data
    mocap = model.body_mocapid[model.body("goal_marker").id]
    saved, images = data.mocap_pos[mocap].copy(), []
    for pos in (saved, np.array([5.0, 5.0, -3.0]), saved):  # the last one puts it back
        data.mocap_pos[mocap] = pos
        mujoco.mj_kinematics(model, data)
        mujoco.mj_camlight(model, data)  # the wrist camera moves with the arm
        images.append(cams.render(data, camera).astype(int))
    np.testing.assert_array_equal(images[0], images[2])
    return np.abs(images[0] - images[1]).sum(axis=-1) > 0


def place_tcp(sim, tcp: np.ndarray) -> None:
    sim.data.qpos[:6] = sim.solve_ik(tcp, np.zeros(3), Q_SEED)
    mujoco.mj_kinematics(sim.model, sim.data)
    mujoco.mj_camlight(sim.model, sim.data)


@pytest.mark.parametrize("profile", sorted(PROFILES))
def test_goal_marker_centre_is_away_from_the_front_image_border(profile, make_env):
    env = make_env("PHRIObstacle", human_profile=profile)
    sim = env.unwrapped.sim
    marker = sim.model.body("goal_marker").id
    margins, sides = [], set()
    for seed in SEEDS:
        env.reset(seed=seed)
        rules = env.unwrapped.task_rules
        ball = sim.data.xpos[marker]
        np.testing.assert_allclose(ball, rules.target)
        column, row = project(sim, "front", ball)
        margins.append(min(column, row, IMAGE_SIZE - column, IMAGE_SIZE - row))
        sides.add(np.sign(rules.target[1]))
    assert min(margins) >= MARGIN_PX, (profile, min(margins))
    assert sides == {-1.0, 1.0}  # both path directions were drawn


def test_projection_matches_the_rendered_front_image(make_env):
    env = make_env("PHRIObstacle", render_cameras=True, image_size=IMAGE_SIZE)
    for seed in (0, 4):  # B on either side
        env.reset(seed=seed)
        column, row = project(env.unwrapped.sim, "front", env.unwrapped.task_rules.target)
        assert marker_pixels(env, "front")[int(row), int(column)]


def test_wrist_camera_sees_the_marker_with_the_tcp_at_the_goal(make_env):
    env = make_env("PHRIObstacle", render_cameras=True, image_size=IMAGE_SIZE)
    sim = env.unwrapped.sim
    for seed in (0, 4):
        env.reset(seed=seed)
        target = env.unwrapped.task_rules.target
        for offset in ([0, 0, 0], [0.03, 0, 0], [-0.03, 0, 0], [0, 0.03, 0], [0, -0.03, 0], [0, 0, 0.03]):
            place_tcp(sim, target + np.array(offset))
            np.testing.assert_allclose(sim.data.site_xpos[sim.tcp_id], target + np.array(offset), atol=2e-3)
            assert marker_pixels(env, "wrist").sum() > 10, (seed, offset)


def arm_clearance(sim, obstacle: str) -> float:
    """The shortest distance (m) from any geom of the arm (link1 and below) to the obstacle geom."""
    model, data = sim.model, sim.data
    link1 = model.body("link1").id

    def in_arm(body: int) -> bool:
        while body:
            if body == link1:
                return True
            body = model.body_parentid[body]
        return False

    target, fromto = model.geom(obstacle).id, np.zeros(6)
    return min(mujoco.mj_geomDistance(model, data, g, target, 0.5, fromto)
               for g in range(model.ngeom) if in_arm(model.geom_bodyid[g]))


def test_obstacle_stays_between_a_and_b_and_clear_of_the_arm_at_both_ends(make_env):
    env = make_env("PHRIObstacle")
    sim = env.unwrapped.sim
    for seed in range(20):
        env.reset(seed=seed)
        rules = env.unwrapped.task_rules
        along = (rules.obstacle_centre - rules.start) @ rules.direction
        assert 0 < along < np.linalg.norm(rules.target - rules.start)
        for tcp in (rules.start, rules.target):
            place_tcp(sim, tcp)
            assert arm_clearance(sim, f"obstacle_{rules.kind}") > 0.01, (seed, rules.kind, tcp)


def test_the_human_lets_go_where_the_gripper_clears_the_obstacle_at_the_path_height(make_env):
    """The human lets go at its last via point and the robot heads on for B at the path's height: from
    there the gripper clears the box the physics collides with by the detour's clearance. (A box twice as
    long along the path as the human's script assumed left the fingers 1.7 cm from it, not 3.5.)"""
    env = make_env("PHRIObstacle")
    sim = env.unwrapped.sim
    kinds = set()
    for seed in range(20):
        env.reset(seed=seed)
        rules = env.unwrapped.task_rules
        release = rules.via[-1].copy()
        release[2] = rules.start[2]
        place_tcp(sim, release)
        clearance = arm_clearance(sim, f"obstacle_{rules.kind}")
        assert clearance > CLEARANCE - 0.01, (seed, rules.kind, clearance)
        kinds.add(rules.kind)
    assert kinds == {"low", "high"}
