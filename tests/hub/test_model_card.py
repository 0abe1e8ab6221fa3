"""The IDAGC model card: what it is, the features, and only metrics a run actually measured."""

import json
from types import SimpleNamespace

from lerobot.configs.types import FeatureType, PolicyFeature

from lerobot_policy_idagc import ActingConfig, ExtrasConfig, IDAGCConfig
from lerobot_policy_idagc.model_card import METRICS_FILE, idagc_model_card


def _run(output_dir):
    """The parts of a TrainPipelineConfig the card reads."""
    return SimpleNamespace(output_dir=output_dir, steps=100, batch_size=8, seed=1,
                           optimizer=SimpleNamespace(type="adamw", lr=1e-4))


def _config():
    config = IDAGCConfig(use_force=False, use_intent=False, use_mode_head=False, use_state=False,
                         acting=ActingConfig(intent_setpoint_lookahead_s=None, compliance_stiffness=None),
                         extras=ExtrasConfig(use_track_token=False), repo_id="user/card_test")
    config.input_features = {"observation.images.front": PolicyFeature(FeatureType.VISUAL, (3, 32, 32))}
    config.output_features = {"action": PolicyFeature(FeatureType.ACTION, (7,))}
    return config


def test_card_without_metrics_says_none_were_measured(hub, tmp_path):
    card = str(idagc_model_card(_config(), "user/data", None, None, cfg=_run(tmp_path)))
    assert "# IDAGC policy: user/card_test" in card
    assert "`observation.images.front`" in card and "Enabled modalities: language, FiLM." in card
    assert "None were measured before this push" in card
    assert "100 steps, batch 8, seed 1" in card
    assert "lerobot-eval --policy.path=user/card_test --env.type=ur5_hrc" in card


def test_card_reports_the_metrics_file_of_the_run(hub, tmp_path):
    (tmp_path / METRICS_FILE).write_text(json.dumps(
        {"metrics": {"GuidedPlace-v0 success %": 75.0}, "source": "lerobot-eval ... --seed=100000"}))
    card = str(idagc_model_card(_config(), "user/data", None, None, cfg=_run(tmp_path)))
    assert "| GuidedPlace-v0 success % | 75.0 |" in card
    assert "Source: `lerobot-eval ... --seed=100000`" in card
    assert "None were measured" not in card
