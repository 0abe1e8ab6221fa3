"""IDAGC pre/post-processing: normalization of every input and the cached task embedding.

Pre:  rename -> add batch dim -> check the raw observation -> task string to MiniLM embedding -> device -> normalize
Post: unnormalize action -> cpu
"""

from dataclasses import dataclass, field
from typing import Any

import torch
from lerobot.configs.types import FeatureType, PipelineFeatureType, PolicyFeature
from lerobot.processor import (
    EnvTransition,
    PolicyAction,
    PolicyProcessorPipeline,
    ProcessorStep,
    ProcessorStepRegistry,
    TransitionKey,
    make_default_policy_processor_steps,
    make_policy_processor_pipelines,
)

from . import keys
from .configuration_idagc import IDAGCConfig
from .encoders.language import EMBEDDING_DIM, TaskEmbeddingCache
from .input_checks import ObservationCheckStep


@ProcessorStepRegistry.register(name="idagc_task_embedding")
@dataclass
class TaskEmbeddingProcessorStep(ProcessorStep):
    """Adds the frozen MiniLM embedding of the `task` string as `observation.language.embedding` (B, 384).

    Embeddings are cached per task string and saved with the pipeline, so a saved policy
    evaluated on its training tasks never loads the sentence model.
    """

    text_model_path: str | None = None
    task_key: str = "task"
    tasks: list[str] = field(default_factory=list)  # cached task strings, in the order of the saved tensor

    def __post_init__(self):
        self._cache = TaskEmbeddingCache(self.text_model_path)

    def __call__(self, transition: EnvTransition) -> EnvTransition:
        complementary = transition.get(TransitionKey.COMPLEMENTARY_DATA) or {}
        task = complementary.get(self.task_key)
        if task is None:
            raise ValueError(
                f"IDAGC needs the '{self.task_key}' instruction string in every batch (use_language=true); "
                "none was given. Pass it, or train with --policy.use_language=false."
            )
        tasks = [task] if isinstance(task, str) else list(task)
        observation = dict(transition.get(TransitionKey.OBSERVATION) or {})
        observation[keys.TASK_EMBEDDING] = self._cache(tasks)
        new_transition = transition.copy()
        new_transition[TransitionKey.OBSERVATION] = observation
        return new_transition

    def get_config(self) -> dict[str, Any]:
        return {"text_model_path": self.text_model_path, "task_key": self.task_key,
                "tasks": list(self._cache.embeddings)}

    def state_dict(self) -> dict[str, torch.Tensor]:
        if not self._cache.embeddings:
            return {}
        return {"embeddings": torch.stack(list(self._cache.embeddings.values())).contiguous()}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        embeddings = state.get("embeddings")
        if embeddings is None or len(self.tasks) != embeddings.shape[0]:
            raise ValueError("idagc_task_embedding: saved task list and embedding tensor do not match.")
        self._cache = TaskEmbeddingCache(self.text_model_path, dict(zip(self.tasks, embeddings, strict=True)))

    def transform_features(
        self, features: dict[PipelineFeatureType, dict[str, PolicyFeature]]
    ) -> dict[PipelineFeatureType, dict[str, PolicyFeature]]:
        features[PipelineFeatureType.OBSERVATION][keys.TASK_EMBEDDING] = PolicyFeature(
            type=FeatureType.LANGUAGE, shape=(EMBEDDING_DIM,)
        )
        return features


def required_stat_keys(config: IDAGCConfig) -> list[str]:
    """Every numeric feature the network reads: each must have mean/std stats."""
    required = [*config.camera_keys, keys.ACTION]
    if config.use_state:
        required.append(keys.STATE)
    if config.use_force:
        required.append(keys.FORCE)
    if config.use_intent:
        required.append(config.intent_track_key)
    return required


def check_stats(config: IDAGCConfig, dataset_stats: dict[str, dict[str, Any]] | None) -> None:
    """LeRobot's normalizer silently passes through keys without stats; IDAGC refuses to."""
    if dataset_stats is None:
        raise ValueError("make_idagc_pre_post_processors needs dataset_stats (the dataset's meta.stats).")
    missing = [k for k in required_stat_keys(config)
               if not {"mean", "std"} <= set(dataset_stats.get(k, {}))]
    if missing:
        raise ValueError(f"IDAGC: no mean/std stats for {missing}; they would pass through unnormalized.")


def make_idagc_pre_post_processors(
    config: IDAGCConfig,
    dataset_stats: dict[str, dict[str, torch.Tensor]] | None = None,
    dataset_meta: Any = None,
) -> tuple[
    PolicyProcessorPipeline[dict[str, Any], dict[str, Any]],
    PolicyProcessorPipeline[PolicyAction, PolicyAction],
]:
    check_stats(config, dataset_stats)
    steps = make_default_policy_processor_steps(config, dataset_stats)
    image_shape = next(iter(config.image_features.values())).shape if config.image_features else None
    check = ObservationCheckStep(image_shape=None if image_shape is None else list(image_shape),
                                 obs_window=config.obs_window, resizes=config.image_resize is not None)
    input_steps = [steps.rename_observations, steps.add_batch_dim, check]
    if config.use_language:
        input_steps.append(TaskEmbeddingProcessorStep(text_model_path=config.text_model_path))
    input_steps += [steps.to_device, steps.normalize]
    return make_policy_processor_pipelines(input_steps=input_steps, output_steps=[steps.unnormalize, steps.to_cpu])
