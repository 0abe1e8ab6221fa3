"""WritingAssist: the gym contract, the human's phases and spoken instruction, the expert, the letters, bad input."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from lerobot_env_ur5hrc import PROFILES, make_expert
from lerobot_env_ur5hrc.letters import HELD_OUT_LETTER, LETTERS, TRAINING_LETTERS
from lerobot_env_ur5hrc.metrics import phri_summary
from lerobot_env_ur5hrc.tasks import MODE_AUTONOMOUS, MODE_PHYSICAL, MODE_REMOTE
from lerobot_env_ur5hrc.tasks.writing_assist import INSTRUCTION, RETURN_INSTRUCTIONS, TRACKING_TOLERANCE

TASK = "WritingAssist"

# gymnasium warns about unbounded Box spaces (the position/velocity windows are unbounded by nature).
pytestmark = pytest.mark.filterwarnings("ignore:.*Box.*space:UserWarning")


def _runs(values) -> list:
    """Consecutive duplicates dropped: [0, 0, 1, 1, 0] -> [0, 1, 0]."""
    return [v for i, v in enumerate(values) if i == 0 or v != values[i - 1]]


def test_check_env_passes_state_only_and_with_cameras(make_env):
    env = make_env(TASK)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.spec.id == "lerobot_env_ur5hrc/WritingAssist-v0"
    assert env.spec.max_episode_steps == env.unwrapped.task_rules.max_episode_steps
    env = make_env(TASK, render_cameras=True, image_size=32)
    check_env(env.unwrapped, skip_render_check=False)
    obs, _ = env.reset(seed=0)
    assert obs["pixels"]["front"].shape == (32, 32, 3) and obs["pixels"]["front"].std() > 1.0


@pytest.mark.parametrize("profile", sorted(PROFILES))
def test_expert_writes_the_letter_and_puts_the_marker_back_with_every_profile(profile, make_env, rollout):
    env = make_env(TASK, human_profile=profile)
    for seed in range(2):
        steps = rollout(env, seed=seed)
        info = steps[-1][1]
        assert info["is_success"] and info["stages_reached"] == 4, (profile, seed, len(steps))
        writing = info["writing"]
        assert writing["tracking_error_m"] <= TRACKING_TOLERANCE, writing
        assert writing["mu"] > 0.5 and writing["theta_deg"] < 90.0 and writing["w_pos_j"] >= writing["w_j"], writing


def test_modes_run_autonomous_remote_physical_autonomous_and_the_instruction_changes_after_the_release(make_env):
    env = make_env(TASK)
    obs, _ = env.reset(seed=3)
    expert = make_expert(env)
    expert.reset()
    rules = env.unwrapped.task_rules
    texts, modes, ee, stages = [env.unwrapped.task], [], [], []
    for _ in range(env.spec.max_episode_steps):
        obs, _, terminated, truncated, info = env.step(expert(obs))
        texts.append(env.unwrapped.task)  # what lerobot-eval's rollout reads before the next action
        modes.append(info["mode"])
        ee.append(info["ee_pos"])
        stages.append(info["stages_reached"])
        if terminated or truncated:
            break
    assert info["is_success"]
    assert _runs(modes) == [MODE_AUTONOMOUS, MODE_REMOTE, MODE_PHYSICAL, MODE_AUTONOMOUS]
    assert rules.return_instruction in RETURN_INSTRUCTIONS
    assert texts[0] == INSTRUCTION and _runs(texts) == [INSTRUCTION, rules.return_instruction]
    spoken = texts.index(rules.return_instruction) - 1  # the step that gave the instruction
    released = len(modes) - modes[::-1].index(MODE_PHYSICAL)  # the step the human let go
    assert spoken > released  # it lets go first, then speaks
    # Nothing asked yet: the expert holds the marker where the human left it, and nothing is placed.
    assert np.linalg.norm(ee[spoken - 1] - ee[released]) < 0.01
    assert max(stages[:spoken]) == 3 and stages[-1] == 4


def test_a_conflicting_human_changes_its_mind_about_where_to_start_writing(make_env, rollout):
    env = make_env(TASK, human_profile="conflicting")
    steps = rollout(env, seed=4)
    flagged = [i for i, (_, info) in enumerate(steps) if info["intent_changed"]]
    assert len(flagged) == len(env.unwrapped.task_rules.human.intent_change_times) == 1
    assert steps[flagged[0]][1]["mode"] == MODE_PHYSICAL and steps[-1][1]["is_success"]


def test_writing_figures_match_the_metrics_of_the_per_tick_histories(make_env, rollout):
    """info["writing"] is phri_summary over the ticks of the steps that ran coupled (the step after each
    step whose info says physical), the histories any evaluation gets from info."""
    env = make_env(TASK, human_profile="oscillatory")
    steps = rollout(env, seed=1)
    modes = [info["mode"] for _, info in steps]
    coupled = [i for i in range(1, len(steps)) if modes[i - 1] == MODE_PHYSICAL]
    keys = ("f_h_ticks", "f_r_ticks", "ee_pos_ticks")
    ticks = {key: np.concatenate([steps[i][1][key] for i in coupled]) for key in keys}
    expected = phri_summary(ticks["f_h_ticks"], ticks["f_r_ticks"], ticks["ee_pos_ticks"])
    writing = steps[-1][1]["writing"]
    for key in ("theta_deg", "i_asst_n", "mu", "w_j", "w_pos_j", "valid_samples"):
        assert writing[key] == pytest.approx(expected[key], rel=1e-4, abs=1e-6), key
    assert all("writing" not in info for _, info in steps[: coupled[-1]])  # there once the human lets go


def test_a_robot_that_stiffly_ignores_the_writing_human_writes_nothing(make_env):
    env = make_env(TASK)
    obs, _ = env.reset(seed=0)
    expert = make_expert(env)
    expert.reset()
    rules = env.unwrapped.task_rules
    while rules.phase != "write":
        obs, *_ = env.step(expert(obs))
    hold = np.concatenate([obs["agent_pos"][7:10], [0.0, 0.0, 0.0, 1.0]]).astype(np.float32)
    for _ in range(150):  # longer than the human needs for any letter
        obs, _, terminated, truncated, info = env.step(hold)
        assert not terminated
    assert rules.phase == "write" and info["stages_reached"] == 2  # the human never gets to let go
    assert env.unwrapped.task == INSTRUCTION


def test_a_robot_that_holds_still_reaches_no_stage(make_env, rollout):
    env = make_env(TASK)
    obs, _ = env.reset(seed=0)
    still = np.concatenate([obs["agent_pos"][7:13], [0.0]]).astype(np.float32)
    steps = rollout(env, seed=0, policy=lambda obs: still, max_steps=40)
    assert [info["stages_reached"] for _, info in steps] == [0] * 40
    assert all(info["mode"] == MODE_AUTONOMOUS for _, info in steps)  # the hand waits for the marker


def test_an_episode_cut_while_the_marker_is_held_leaves_the_next_one_whole(make_env, rollout):
    # lerobot-eval resets an env whose last episode (or the one it ran on after finishing) ended holding the
    # marker: the held marker collides with nothing, and the next episode must not inherit that.
    env = make_env(TASK)
    steps = rollout(env, seed=0)
    held = next(i for i, (_, info) in enumerate(steps) if info["stages_reached"] >= 1)
    cut = rollout(env, seed=0, max_steps=held + 3)
    assert env.unwrapped.sim.held_object is not None and cut[-1][1]["stages_reached"] >= 1
    info = rollout(env, seed=1)[-1][1]
    assert info["is_success"] and info["stages_reached"] == 4


def test_same_seed_same_episode_bit_exact(make_env, rollout):
    runs = [rollout(make_env(TASK, human_profile="conflicting"), seed=5, max_steps=120) for _ in range(2)]
    for (obs_a, info_a), (obs_b, info_b) in zip(*runs, strict=True):
        for key in ("agent_pos", "force", "motion", "human"):
            np.testing.assert_array_equal(obs_a[key], obs_b[key])
        np.testing.assert_array_equal(info_a["f_h_ticks"], info_b["f_h_ticks"])
    env = make_env(TASK)
    env.reset(seed=5)
    first = (env.unwrapped.task_rules.letter, env.unwrapped.task_rules.sheet.copy())
    env.reset(seed=6)
    assert (env.unwrapped.task_rules.letter, *env.unwrapped.task_rules.sheet) != (first[0], *first[1])


def test_the_held_out_letter_is_drawn_only_when_asked_for(make_env, rollout):
    env = make_env(TASK)
    drawn = set()
    for seed in range(60):
        env.reset(seed=seed)
        drawn.add(env.unwrapped.task_rules.letter)
    assert HELD_OUT_LETTER not in drawn and drawn <= set(TRAINING_LETTERS) and len(drawn) >= 10
    assert set(TRAINING_LETTERS) | {HELD_OUT_LETTER} == set(LETTERS)
    env = make_env(TASK, task_options={"letters": HELD_OUT_LETTER})
    steps = rollout(env, seed=0)
    assert env.unwrapped.task_rules.letter == HELD_OUT_LETTER and steps[-1][1]["is_success"]


def test_bad_letters_profiles_and_options_are_clear_errors():
    gym_id = f"lerobot_env_ur5hrc/{TASK}-v0"
    for letters in ("Q", "a", "", ["A", "AB"]):
        with pytest.raises(ValueError, match=r"valid letters: AEFHIKLMNTVWXYZ"):
            gym.make(gym_id, render_cameras=False, task_options={"letters": letters})
    with pytest.raises(ValueError, match=r"valid profiles: \['aggressive', 'conflicting', 'hesitant'"):
        gym.make(gym_id, render_cameras=False, human_profile="sleepy")
    with pytest.raises(ValueError, match="takes the options \\['letters'\\]"):
        gym.make(gym_id, render_cameras=False, task_options={"letter": "A"})
    with pytest.raises(ValueError, match="'GuidedPlace' takes the options none"):
        gym.make("lerobot_env_ur5hrc/GuidedPlace-v0", render_cameras=False, task_options={"letters": "A"})


def test_lerobot_eval_picks_the_held_out_letter_through_the_env_config():
    from lerobot.envs.factory import make_env as make_lerobot_env

    from lerobot_env_ur5hrc.lerobot_config import UR5HRCEnvConfig

    config = UR5HRCEnvConfig(task=f"{TASK}-v0", letters=HELD_OUT_LETTER, render_cameras=False)
    assert config.gym_kwargs["task_options"] == {"letters": HELD_OUT_LETTER}
    envs = make_lerobot_env(config, n_envs=1, use_async_envs=False)
    vector_env = next(iter(next(iter(envs.values())).values()))
    vector_env.reset(seed=0)
    assert vector_env.envs[0].unwrapped.task_rules.letter == HELD_OUT_LETTER
    vector_env.close()
