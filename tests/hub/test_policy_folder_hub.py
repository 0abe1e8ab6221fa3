"""A saved LeRobot policy (weights, config, processors) pushed to the fake hub and loaded back.

Uses a tiny ACT (state-only, no pretrained backbone) so it needs no team code and no download.
"""

from __future__ import annotations

from pathlib import Path

import torch
from huggingface_hub import snapshot_download

STATE_DIM, ENV_DIM, ACTION_DIM = 4, 3, 2


def _tiny_act():
    from lerobot.configs.types import FeatureType, NormalizationMode, PolicyFeature
    from lerobot.policies.act.configuration_act import ACTConfig
    from lerobot.policies.act.modeling_act import ACTPolicy
    from lerobot.policies.act.processor_act import make_act_pre_post_processors

    config = ACTConfig(
        input_features={
            "observation.state": PolicyFeature(type=FeatureType.STATE, shape=(STATE_DIM,)),
            "observation.environment_state": PolicyFeature(type=FeatureType.ENV, shape=(ENV_DIM,)),
        },
        output_features={"action": PolicyFeature(type=FeatureType.ACTION, shape=(ACTION_DIM,))},
        normalization_mapping={
            "STATE": NormalizationMode.MEAN_STD,
            "ENV": NormalizationMode.MEAN_STD,
            "ACTION": NormalizationMode.MEAN_STD,
        },
        chunk_size=5,
        n_action_steps=5,
        dim_model=32,
        dim_feedforward=64,
        n_heads=2,
        n_encoder_layers=1,
        n_decoder_layers=1,
        latent_dim=8,
        pretrained_backbone_weights=None,
        device="cpu",
        push_to_hub=False,
    )
    stats = {
        key: {"mean": torch.linspace(-1, 1, dim), "std": torch.linspace(0.5, 2, dim)}
        for key, dim in (("observation.state", STATE_DIM), ("observation.environment_state", ENV_DIM), ("action", ACTION_DIM))
    }
    torch.manual_seed(0)
    policy = ACTPolicy(config)
    preprocessor, postprocessor = make_act_pre_post_processors(config, dataset_stats=stats)
    return policy, preprocessor, postprocessor


def _actions(policy, preprocessor, postprocessor) -> torch.Tensor:
    generator = torch.Generator().manual_seed(1)
    observation = {
        "observation.state": torch.randn(3, STATE_DIM, generator=generator),
        "observation.environment_state": torch.randn(3, ENV_DIM, generator=generator),
    }
    policy.eval()
    policy.reset()
    with torch.no_grad():
        chunk = policy.predict_action_chunk(preprocessor(observation))
    return postprocessor(chunk)


def test_pushed_policy_folder_downloads_byte_identical_and_acts_identically(hub, tmp_path):
    from lerobot.policies.act.modeling_act import ACTPolicy
    from lerobot.policies.factory import make_pre_post_processors

    policy, preprocessor, postprocessor = _tiny_act()
    saved = tmp_path / "pretrained_model"
    policy.save_pretrained(saved)
    preprocessor.save_pretrained(saved)
    postprocessor.save_pretrained(saved)

    policy.push_to_hub("user/tiny_act")
    preprocessor.push_to_hub("user/tiny_act")
    postprocessor.push_to_hub("user/tiny_act")

    snapshot = Path(snapshot_download("user/tiny_act", cache_dir=tmp_path / "cache"))
    local_files = {p.name: p.read_bytes() for p in saved.iterdir()}
    hub_files = {p.name: p.read_bytes() for p in snapshot.iterdir() if p.name not in (".gitattributes", "README.md")}
    assert sorted(hub_files) == sorted(local_files)
    assert {"config.json", "model.safetensors", "policy_preprocessor.json", "policy_postprocessor.json"} <= set(hub_files)
    assert hub_files == local_files

    loaded = ACTPolicy.from_pretrained("user/tiny_act")
    # The factory call lerobot-eval makes for --policy.path=<repo_id>.
    loaded_pre, loaded_post = make_pre_post_processors(loaded.config, pretrained_path="user/tiny_act")
    expected = _actions(policy, preprocessor, postprocessor)
    torch.testing.assert_close(_actions(loaded, loaded_pre, loaded_post), expected, rtol=0, atol=0)
    assert expected.shape == (3, 5, ACTION_DIM)
