"""Bad input is an error that names the key and the fix, where the user meets it: the lerobot-train CLI, the
preprocessor + select_action chain that lerobot-eval runs, and the config."""

import logging
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from lerobot_policy_idagc import IDAGCConfig
from lerobot_policy_idagc.acting import FORCE_RANGE_N, compliance_offset

BIN = Path(sys.executable).parent


def _observation(batch: dict, n: int = 2) -> dict:
    obs = {k: v[:n].clone() for k, v in batch.items() if k.startswith("observation.")}
    obs["task"] = batch["task"][:n]
    return obs


@pytest.fixture(scope="module")
def policy_and_batch(synthetic_dataset_root, build_tiny_policy, load_training_batch):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root, image_resize=None)
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    return policy, pre, raw


@pytest.mark.parametrize("flag, message", [
    ("--policy.chunk_size=0", "chunk_size must be a positive integer, got 0: pass e.g. --policy.chunk_size=10"),
    ("--policy.extras.intent_patch_size=7", "intent_patch_size (7) must divide obs_window (50)"),
])
def test_lerobot_train_shows_the_configs_own_message(flag, message, tmp_path):
    """draccus replaces a config error by 'Couldn't instantiate class'; the config's message is logged first."""
    result = subprocess.run([str(BIN / "lerobot-train"), "--policy.type=idagc", flag, "--dataset.repo_id=local/x",
                             f"--output_dir={tmp_path / 'run'}"], capture_output=True, text=True, timeout=300,
                            env={**os.environ, "HF_HUB_OFFLINE": "1"})
    assert result.returncode != 0
    assert message in result.stdout + result.stderr


@pytest.mark.parametrize("key", ["observation.force", "observation.state", "observation.human",
                                 "observation.images.front"])
def test_a_non_finite_input_is_an_error_naming_the_key_and_leaves_the_ensemble_clean(policy_and_batch, key):
    policy, pre, raw = policy_and_batch
    clean = [_observation(raw) for _ in range(2)]
    policy.reset()
    expected = [policy.select_action(pre(dict(obs))) for obs in clean]
    bad = _observation(raw)
    bad[key].view(-1)[3] = float("nan")
    policy.reset()
    policy.select_action(pre(dict(clean[0])))
    with pytest.raises(ValueError, match=f"'{key}' holds NaN or inf"):
        policy.select_action(pre(bad))
    # The refused step touched nothing: the next clean step acts as if it never happened.
    torch.testing.assert_close(policy.select_action(pre(dict(clean[1]))), expected[1], rtol=0, atol=0)


def test_select_action_refuses_nan_that_bypassed_the_preprocessor(policy_and_batch):
    policy, pre, raw = policy_and_batch
    batch = pre(_observation(raw))
    batch["observation.force"][0, -1, 0] = float("inf")
    policy.reset()
    with pytest.raises(ValueError, match="'observation.force' holds NaN or inf"):
        policy.select_action(batch)


def test_compliance_is_bounded_by_the_sensors_range():
    offset = compliance_offset(torch.tensor([[1e6, 0.0, 0.0]]), stiffness=500.0)
    torch.testing.assert_close(offset, torch.tensor([[(FORCE_RANGE_N - 0.5) / 500.0, 0.0, 0.0]]))


@pytest.mark.parametrize("change, message", [
    (lambda image: torch.nn.functional.interpolate(image, size=(64, 64)), r"is 64x64.*--env.image_size=128"),
    (lambda image: image[:, :, :, :100], r"is 128x100.*--env.image_size=128"),
    (lambda image: image[:, :1], r"a view must be \(B, 3, H, W\)"),
    (lambda image: image * 255.0, r"values in \[40, 239\]; views must lie in \[0, 1\]"),
])
def test_wrong_images_are_errors_naming_the_fix(policy_and_batch, change, message):
    policy, pre, raw = policy_and_batch
    obs = _observation(raw)
    obs["observation.images.front"] = change(obs["observation.images.front"])
    policy.reset()
    with pytest.raises(ValueError, match=message):
        policy.select_action(pre(obs))


def test_a_policy_that_resizes_takes_any_view_size_and_says_so_once(synthetic_dataset_root, build_tiny_policy,
                                                                   load_training_batch, caplog):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root, image_resize=32)
    obs = _observation(load_training_batch(synthetic_dataset_root, policy.config)[0])
    obs["observation.images.front"] = torch.nn.functional.interpolate(obs["observation.images.front"], size=(64, 64))
    obs["observation.images.wrist"] = torch.nn.functional.interpolate(obs["observation.images.wrist"], size=(64, 64))
    policy.reset()
    with caplog.at_level(logging.INFO):
        for _ in range(2):
            assert torch.isfinite(policy.select_action(pre(dict(obs)))).all()
    assert sum("resizes the views" in r.message for r in caplog.records) == 1


def test_a_window_of_another_length_names_the_env_flag(policy_and_batch):
    policy, pre, raw = policy_and_batch
    obs = _observation(raw)
    obs["observation.force"] = obs["observation.force"][:, -30:]
    with pytest.raises(ValueError, match=r"\(50, 6\): pass --env.obs_window=50"):
        policy.select_action(pre(obs))


def test_unbatched_input_and_a_batch_size_change_without_reset_are_errors(policy_and_batch):
    policy, pre, raw = policy_and_batch
    batch = pre(_observation(raw))
    policy.reset()
    with pytest.raises(ValueError, match="batched observations"):
        policy.select_action({k: v[0] if isinstance(v, torch.Tensor) else v for k, v in batch.items()})
    policy.select_action(batch)
    with pytest.raises(ValueError, match="batch size changed from 2 to 1 without policy.reset"):
        policy.select_action({k: v[:1] if isinstance(v, torch.Tensor) else v for k, v in batch.items()})
    policy.reset()
    assert policy.select_action({k: v[:1] if isinstance(v, torch.Tensor) else v for k, v in batch.items()}).shape[0] == 1


@pytest.mark.parametrize("settings, message", [
    (dict(n_heads=0), "n_heads must be a positive integer"),
    (dict(image_resize=0), r"image_resize must be a positive integer, got 0: pass e.g. --policy.image_resize=null"),
    (dict(spatial_softmax_keypoints=0), "spatial_softmax_keypoints must be a positive integer"),
    (dict(latent_dim=0), "latent_dim must be a positive integer"),
    (dict(n_action_steps=0), "n_action_steps must be a positive integer"),
    (dict(temporal_ensemble_coeff=math.nan), "temporal_ensemble_coeff must be a finite number"),
    (dict(mode_weight=-1.0), "mode_weight must be a finite number >= 0"),
])
def test_bad_settings_are_errors_naming_the_key(settings, message):
    with pytest.raises(ValueError, match=message):
        IDAGCConfig(**settings)
