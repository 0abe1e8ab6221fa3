"""What the cameras may and may not see: the obstacle never, the slots only once the arm is guided there,
PHRIObstacle's goal marker and WritingAssist's marker holder always, clear of the front view's border."""

import mujoco
import numpy as np

from lerobot_env_ur5hrc import make_expert
from lerobot_env_ur5hrc.sim import OBSTACLE_GROUP


def render_both(env) -> list[np.ndarray]:
    sim, cams = env.unwrapped.sim, env.unwrapped._cameras()
    mujoco.mj_kinematics(sim.model, sim.data)
    return [cams.render(sim.data, cam) for cam in ("front", "wrist")]


def render_without(env, body: str) -> list[np.ndarray]:
    """The two views with `body` moved far away (restored afterwards)."""
    sim = env.unwrapped.sim
    mocap = sim.model.body_mocapid[sim.model.body(body).id]
    saved = sim.data.mocap_pos[mocap].copy()
    sim.data.mocap_pos[mocap] = [5.0, 5.0, -3.0]
    images = render_both(env)
    sim.data.mocap_pos[mocap] = saved
    mujoco.mj_kinematics(sim.model, sim.data)
    return images


def test_obstacle_is_in_view_but_never_rendered(make_env):
    env = make_env("PHRIObstacle", render_cameras=True, image_size=64)
    for seed in range(4):
        env.reset(seed=seed)
        body = f"obstacle_{env.unwrapped.task_rules.kind}"
        with_obstacle, without = render_both(env), render_without(env, body)
        for a, b in zip(with_obstacle, without, strict=True):
            np.testing.assert_array_equal(a, b)
        # It stands in the front camera's field of view: showing its geom group reveals it.
        option = env.unwrapped._cameras()._option
        option.geomgroup[OBSTACLE_GROUP] = 1
        revealed = render_both(env)[0]
        option.geomgroup[OBSTACLE_GROUP] = 0
        assert np.abs(revealed.astype(int) - with_obstacle[0]).sum() > 0


def test_phri_goal_marker_stands_at_b_in_the_front_view(make_env):
    env = make_env("PHRIObstacle", render_cameras=True, image_size=64)
    sim = env.unwrapped.sim
    for seed in range(6):  # both path directions
        env.reset(seed=seed)
        target = env.unwrapped.task_rules.target
        mujoco.mj_kinematics(sim.model, sim.data)
        np.testing.assert_allclose(sim.data.xpos[sim.model.body("goal_marker").id], target)
        post = sim.model.geom("goal_post").id
        assert abs(sim.data.geom_xpos[post, 2] - sim.model.geom_size[post, 1]) < 1e-9  # its foot on the table
        front, front_without = render_both(env)[0], render_without(env, "goal_marker")[0]
        assert np.abs(front.astype(int) - front_without).sum() > 0


def test_writing_marker_holder_stands_clear_of_the_front_view_border(make_env):
    env = make_env("WritingAssist", render_cameras=True, image_size=64)
    for seed in range(10):  # both sides of the table
        env.reset(seed=seed)
        front, front_without = render_both(env)[0], render_without(env, "marker_holder")[0]
        columns = np.flatnonzero(np.abs(front.astype(int) - front_without).sum(axis=(0, 2)))
        assert columns.size, seed
        assert columns.min() >= 12 and columns.max() <= 63 - 12, (seed, columns)


def test_goal_marker_is_off_the_table_in_the_other_tasks(make_env):
    for task in ("RemoteHandover", "GuidedPlace"):
        env = make_env(task, render_cameras=True, image_size=64)
        env.reset(seed=0)
        sim = env.unwrapped.sim
        mujoco.mj_kinematics(sim.model, sim.data)
        assert sim.data.xpos[sim.model.body("goal_marker").id][2] < 0


def test_slots_stay_out_of_view_until_the_human_guides_the_arm_there(make_env):
    env = make_env("GuidedPlace", render_cameras=True, image_size=64)
    obs, _ = env.reset(seed=2)
    expert = make_expert(env)
    expert.reset()
    rules = env.unwrapped.task_rules
    slot = f"slot_{rules.right_slot}"
    checked = 0
    while rules.phase == "bring":
        if checked % 5 == 0:
            for a, b in zip(render_both(env), render_without(env, slot), strict=True):
                np.testing.assert_array_equal(a, b)
        obs, _, terminated, truncated, _ = env.step(expert(obs))
        checked += 1
        assert not (terminated or truncated)
    while rules.phase != "place":
        obs, _, terminated, truncated, _ = env.step(expert(obs))
        assert not (terminated or truncated)
    wrist, wrist_without_slot = render_both(env)[1], render_without(env, slot)[1]
    assert np.abs(wrist.astype(int) - wrist_without_slot).sum() > 0  # now the wrist camera sees it
    assert checked > 10
