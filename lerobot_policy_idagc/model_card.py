"""The model card pushed with an IDAGC checkpoint: what IDAGC is, what it was trained on, how to load it.

Metrics come from `idagc_metrics.json` in the training output directory when a
run wrote one (`{"metrics": {name: value}, "source": "command that measured them"}`);
a card never invents numbers.
"""

from __future__ import annotations

import json
from importlib.resources import files
from pathlib import Path

from huggingface_hub import ModelCard, ModelCardData
from lerobot.policies.pretrained import _build_card_context

METRICS_FILE = "idagc_metrics.json"


def _measured(cfg) -> tuple[dict, str]:
    path = Path(getattr(cfg, "output_dir", "") or "") / METRICS_FILE
    if not path.is_file():
        return {}, ""
    raw = json.loads(path.read_text())
    return dict(raw.get("metrics", {})), str(raw.get("source", path))


def idagc_model_card(config, dataset_repo_id: str, license: str | None, tags: list[str] | None,
                     cfg=None, dataset_meta=None) -> ModelCard:
    card_data = ModelCardData(
        license=license or "apache-2.0", library_name="lerobot", pipeline_tag="robotics",
        tags=sorted(set(tags or []) | {"robotics", "lerobot", "idagc", "human-robot-collaboration"}),
        model_name="idagc", datasets=dataset_repo_id,
    )
    context = _build_card_context(cfg, dataset_meta, config.input_features, config.output_features)
    metrics, source = _measured(cfg)
    modalities = [name for name, on in (("language", config.use_language), ("state", config.use_state),
                                        ("force", config.use_force), ("intent encoder", config.use_intent),
                                        ("hand track", config.use_intent and config.use_human_track), ("FiLM", config.use_film)) if on]
    context.update(
        policy_repo_id=getattr(config, "repo_id", None), obs_window=config.obs_window,
        future_window=config.future_window, chunk_size=config.chunk_size,
        ensemble_coeff=config.temporal_ensemble_coeff, modalities=", ".join(modalities) or "vision only",
        metrics=metrics, metrics_source=source,
    )
    template = files("lerobot_policy_idagc").joinpath("templates/idagc_modelcard_template.md").read_text()
    card = ModelCard.from_template(card_data, template_str=template, **context)
    card.validate()
    return card
