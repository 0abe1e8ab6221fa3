"""The scripted human: intent changes are real and reported, and the five profiles behave differently."""

import numpy as np
import pytest

from lerobot_env_ur5hrc.human import PROFILES, MinJerkSegment, get_profile
from lerobot_env_ur5hrc.tasks import MODE_PHYSICAL


def test_minimum_jerk_segment_starts_and_ends_at_rest():
    seg = MinJerkSegment(1.0, 2.0, np.zeros(3), np.array([0.3, 0.0, -0.1]))
    p0, v0 = seg.sample(1.0)
    p_mid, v_mid = seg.sample(2.0)
    p1, v1 = seg.sample(3.0)
    np.testing.assert_allclose(p0, 0.0)
    np.testing.assert_allclose(p1, [0.3, 0.0, -0.1])
    np.testing.assert_allclose(p_mid, [0.15, 0.0, -0.05])
    np.testing.assert_allclose(v_mid, 1.875 * np.array([0.3, 0.0, -0.1]) / 2.0)  # peak = 1.875 x mean speed
    assert np.abs(v0).max() == 0.0 and np.abs(v1).max() == 0.0


@pytest.mark.parametrize("task", ["PHRIObstacle", "RemoteHandover", "GuidedPlace"])
def test_intent_changes_happen_and_are_flagged_in_info(task, make_env, rollout):
    env = make_env(task, human_profile="conflicting")  # a conflicting human always changes its mind
    steps = rollout(env, seed=4)
    flags = [info["intent_changed"] for _, info in steps]
    change_times = env.unwrapped.task_rules.human.intent_change_times
    assert sum(flags) == len(change_times) >= 1
    # The human's goal moves at (or within a second after) a flagged step.
    goals = np.stack([info["human_goal"] for _, info in steps])
    for index in np.flatnonzero(flags):
        assert np.abs(goals[index : index + 10] - goals[max(index - 11, 0)]).max() > 0.05


def test_phri_obstacle_human_redirects_when_it_notices_the_obstacle(make_env, rollout):
    env = make_env("PHRIObstacle")
    steps = rollout(env, seed=0)
    rules = env.unwrapped.task_rules
    assert rules.noticed and steps[-1][1]["is_success"]
    modes = [info["mode"] for _, info in steps]
    assert modes[0] == MODE_PHYSICAL and modes[-1] == 0  # the human lets go before the end


def profile_signature(make_env, rollout, profile: str) -> dict:
    """Measured behaviour of one profile on PHRIObstacle: once with the expert, once against a robot
    that holds its start pose."""
    env = make_env("PHRIObstacle", human_profile=profile, ft_noise=False)
    # A layout where the conflicting human corrects itself before it notices the obstacle (in others the
    # detour comes first and replaces the correction).
    steps = rollout(env, seed=0)
    coupled = [obs["force"][-10:, :3] for obs, info in steps if info["mode"] == MODE_PHYSICAL]
    force = np.concatenate(coupled)  # the 100 Hz F/T trace while the human holds the handle
    spectrum = np.abs(np.fft.rfft(force - force.mean(axis=0), axis=0)) ** 2
    freqs = np.fft.rfftfreq(len(force), d=0.01)
    band = (freqs > 1.5) & (freqs < 4.0)  # tremor band
    signature = {
        "duration": len(steps),
        "intent_changes": sum(info["intent_changed"] for _, info in steps),
        "tremor_power": float(spectrum[band].sum() / spectrum[1:].sum()),
    }
    obs, _ = env.reset(seed=0)
    hold = np.concatenate([obs["agent_pos"][7:10], np.zeros(4)]).astype(np.float32)
    forces = [np.linalg.norm(env.step(hold)[4]["f_h"]) for _ in range(25)]
    signature["peak_force"] = float(max(forces))
    return signature


def test_each_profile_behaves_measurably_differently(make_env, rollout):
    sig = {name: profile_signature(make_env, rollout, name) for name in PROFILES}
    print({name: {k: round(v, 2) for k, v in s.items()} for name, s in sig.items()})
    assert sig["hesitant"]["duration"] > 1.2 * sig["nominal"]["duration"] > 1.2 * sig["aggressive"]["duration"]
    assert sig["aggressive"]["peak_force"] > sig["nominal"]["peak_force"] + 10 > sig["hesitant"]["peak_force"] + 20
    assert sig["oscillatory"]["tremor_power"] > 2 * max(
        s["tremor_power"] for name, s in sig.items() if name != "oscillatory"
    )
    assert sig["conflicting"]["intent_changes"] > sig["nominal"]["intent_changes"]
    # Every pair differs by a clear margin in at least one measured quantity.
    names = list(sig)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            assert any(abs(sig[a][k] - sig[b][k]) > 0.15 * max(abs(sig[a][k]), abs(sig[b][k]), 1e-9) for k in sig[a]), (a, b)


def test_unknown_profile_names_the_valid_ones():
    with pytest.raises(ValueError, match="valid profiles"):
        get_profile("tired")
