"""The gymnasium contract of every task: spaces, check_env, seeding, bad input, observation windows."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from lerobot_env_ur5hrc import UR5HRCEnv
from lerobot_env_ur5hrc.tasks import MODE_PHYSICAL

TASK_NAMES = ("PHRIObstacle", "RemoteHandover", "GuidedPlace")
INFO_KEYS = {"is_success", "mode", "f_h", "f_r", "ee_pos", "ee_vel", "hand_pos", "human_goal", "scene_goal",
             "intent_changed", "contact_obstacle"}


# gymnasium warns about unbounded Box spaces (the position/velocity windows are unbounded by nature).
pytestmark = pytest.mark.filterwarnings("ignore:.*Box.*space:UserWarning")


@pytest.mark.parametrize("task", TASK_NAMES)
def test_check_env_passes_state_only(task, make_env):
    env = make_env(task)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.spec.max_episode_steps == env.unwrapped.task_rules.max_episode_steps
    assert isinstance(env.unwrapped.task, str) and env.unwrapped.task_description == env.unwrapped.task


def test_check_env_passes_with_cameras_and_renders_rgb(make_env):
    env = make_env("GuidedPlace", render_cameras=True, image_size=32)
    check_env(env.unwrapped, skip_render_check=False)
    obs, _ = env.reset(seed=0)
    for cam in ("front", "wrist"):
        image = obs["pixels"][cam]
        assert image.shape == (32, 32, 3) and image.dtype == np.uint8 and image.std() > 1.0
    frame = env.render()
    assert frame.shape == (32, 32, 3) and frame.dtype == np.uint8


def test_state_only_has_no_pixels(make_env):
    env = make_env("RemoteHandover")
    obs, _ = env.reset(seed=0)
    assert "pixels" not in obs and "pixels" not in env.observation_space.spaces
    assert env.unwrapped._renderer is None  # nothing paid for rendering


@pytest.mark.parametrize("task", TASK_NAMES)
def test_observation_and_info_follow_the_data_contract(task, make_env):
    env = make_env(task, obs_window=20)
    obs, info = env.reset(seed=3)
    assert set(info) >= INFO_KEYS
    for _ in range(3):
        obs, _, _, _, info = env.step(env.action_space.sample())
    assert obs["agent_pos"].shape == (13,) and obs["agent_pos"].dtype == np.float32
    for key in ("force", "motion", "human"):
        assert obs[key].shape == (20, 6) and obs[key].dtype == np.float32
    # Row -1 is the sample at the frame's own time.
    np.testing.assert_allclose(obs["motion"][-1, :3], info["ee_pos"], atol=1e-6)
    np.testing.assert_allclose(obs["motion"][-1, 3:], info["ee_vel"], atol=1e-5)
    np.testing.assert_allclose(obs["human"][-1, :3], info["hand_pos"], atol=1e-6)
    np.testing.assert_allclose(obs["agent_pos"][7:10], info["ee_pos"], atol=1e-6)
    # 100 Hz rows: consecutive motion samples are 10 ms apart, so positions move by about v * 10 ms.
    step = np.diff(obs["motion"][:, :3], axis=0)
    mean_velocity = 0.5 * (obs["motion"][1:, 3:] + obs["motion"][:-1, 3:])
    np.testing.assert_allclose(step, mean_velocity * 0.01, atol=6e-4)
    for key in ("f_h", "f_r", "ee_pos", "ee_vel", "hand_pos", "human_goal", "scene_goal"):
        assert info[key].shape == (3,)


def test_human_window_tracks_the_handle_in_physical_interaction(make_env, rollout):
    env = make_env("PHRIObstacle")
    steps = rollout(env, seed=1, max_steps=20)
    sim = env.unwrapped.sim
    obs, info = steps[-1]
    assert info["mode"] == MODE_PHYSICAL
    np.testing.assert_allclose(obs["human"][-1, :3], sim.handle_pos, atol=0.01)  # the hand holds the handle


@pytest.mark.parametrize("task", TASK_NAMES)
def test_same_seed_same_episode_bit_exact(task, make_env, rollout):
    runs = []
    for _ in range(2):
        env = make_env(task)
        env.action_space.seed(5)
        steps = rollout(env, seed=11, policy=lambda obs, env=env: env.action_space.sample(), max_steps=25)
        runs.append(steps)
    other = rollout(make_env(task), seed=12, max_steps=5)
    assert len(runs[0]) == len(runs[1])
    for (obs_a, info_a), (obs_b, info_b) in zip(*runs, strict=True):
        for key in ("agent_pos", "force", "motion", "human"):
            np.testing.assert_array_equal(obs_a[key], obs_b[key])
        for key in ("f_h", "f_r", "hand_pos", "human_goal"):
            np.testing.assert_array_equal(info_a[key], info_b[key])
    assert not np.array_equal(runs[0][0][0]["agent_pos"], other[0][0]["agent_pos"])


@pytest.mark.parametrize(
    "action, message",
    [(np.zeros(6), "shape"), (np.zeros((7, 1)), "shape"), (np.array([0.5, 0, 0.2, 0, 0, np.nan, 0]), "finite"),
     (np.array([np.inf, 0, 0.2, 0, 0, 0, 0]), "finite")],
)
def test_bad_actions_raise_a_clear_value_error(action, message, make_env):
    env = make_env("PHRIObstacle")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=message):
        env.step(action)


def test_out_of_range_actions_are_clipped_to_the_reachable_workspace(make_env):
    env = make_env("RemoteHandover")
    env.reset(seed=0)
    for _ in range(15):
        _, _, _, _, info = env.step(np.array([5.0, 5.0, 5.0, 0, 0, 0, 3.0]))
    assert np.hypot(*info["ee_pos"][:2]) < 0.76 and info["ee_pos"][2] < 0.56


def test_unknown_task_and_profile_name_the_valid_ones():
    with pytest.raises(ValueError, match="GuidedPlace.*PHRIObstacle.*RemoteHandover"):
        UR5HRCEnv(task="Juggle")
    with pytest.raises(ValueError, match="aggressive.*conflicting.*hesitant.*nominal.*oscillatory"):
        UR5HRCEnv(task="GuidedPlace", human_profile="sleepy")
    with pytest.raises(gym.error.Error):
        gym.make("lerobot_env_ur5hrc/Juggle-v0")


@pytest.mark.parametrize("kwargs, message", [({"obs_window": 0}, "obs_window"), ({"image_size": 4}, "image_size"),
                                             ({"render_mode": "human"}, "render_mode")])
def test_bad_constructor_options_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        UR5HRCEnv(task="PHRIObstacle", **kwargs)
