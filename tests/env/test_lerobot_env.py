"""The `ur5_hrc` EnvConfig against LeRobot's own factory, conversion and the real `lerobot-eval` CLI."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from lerobot.envs.configs import EnvConfig
from lerobot.envs.factory import make_env
from lerobot.envs.utils import env_to_policy_features, preprocess_observation

import lerobot_env_ur5hrc  # noqa: F401
from lerobot_env_ur5hrc.lerobot_config import UR5HRCEnvConfig

BIN = Path(sys.executable).parent


def test_config_is_registered_and_builds_the_gym_env():
    cfg = EnvConfig.get_choice_class("ur5_hrc")(task="RemoteHandover-v0", render_cameras=False, episode_length=7)
    assert cfg.gym_id == "lerobot_env_ur5hrc/RemoteHandover-v0" and cfg.fps == 10
    vec = make_env(cfg, n_envs=1)["ur5_hrc"][0]
    try:
        vec.reset(seed=[0])
        assert vec.call("_max_episode_steps")[0] == 7
        assert vec.call("task_description")[0].startswith("hand me the ")
    finally:
        vec.close()


@pytest.mark.parametrize("render_cameras", [True, False])
def test_features_match_lerobots_observation_conversion(render_cameras):
    cfg = UR5HRCEnvConfig(task="GuidedPlace-v0", image_size=32, obs_window=50, render_cameras=render_cameras)
    expected = env_to_policy_features(cfg)
    vec = make_env(cfg, n_envs=1)["ur5_hrc"][0]
    try:
        obs, _ = vec.reset(seed=[0])
        converted = preprocess_observation(obs)
        action = vec.action_space.sample()
        vec.step(action)
    finally:
        vec.close()
    inputs = {k: v for k, v in expected.items() if k != "action"}
    assert set(converted) == set(inputs)
    for key, feature in inputs.items():
        assert tuple(converted[key].shape[1:]) == tuple(feature.shape), key
    assert expected["action"].shape == action.shape[1:] == (7,)
    assert ("observation.images.front" in inputs) == render_cameras


def test_lerobot_eval_runs_a_policy_on_guided_place(tmp_path):
    """A (randomly initialised, tiny) ACT policy built on the env's features, evaluated by the real CLI."""
    from lerobot.policies.act.configuration_act import ACTConfig
    from lerobot.policies.act.modeling_act import ACTPolicy
    from lerobot.policies.act.processor_act import make_act_pre_post_processors

    features = env_to_policy_features(UR5HRCEnvConfig(task="GuidedPlace-v0", image_size=32))
    config = ACTConfig(
        input_features={k: v for k, v in features.items() if k != "action"},
        output_features={"action": features["action"]},
        device="cpu", push_to_hub=False, pretrained_backbone_weights=None, use_vae=False,
        dim_model=32, n_heads=2, dim_feedforward=64, n_encoder_layers=1, n_decoder_layers=1,
        chunk_size=5, n_action_steps=5,
    )
    policy_dir = tmp_path / "policy"
    ACTPolicy(config).save_pretrained(policy_dir)
    for pipeline in make_act_pre_post_processors(config, dataset_stats=None):
        pipeline.save_pretrained(policy_dir)

    out = tmp_path / "eval"
    cmd = [
        str(BIN / "lerobot-eval"), f"--policy.path={policy_dir}", "--policy.device=cpu",
        "--env.type=ur5_hrc", "--env.task=GuidedPlace-v0", "--env.image_size=32", "--env.episode_length=6",
        "--eval.n_episodes=1", "--eval.batch_size=1", f"--output_dir={out}",
    ]
    env = {**os.environ, "HF_HUB_OFFLINE": "1", "OMP_NUM_THREADS": "1"}
    result = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    info = json.loads((out / "eval_info.json").read_text())
    assert "overall" in info and np.isfinite(info["overall"]["avg_sum_reward"])
