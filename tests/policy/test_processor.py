"""The IDAGC processors: stats checks, the cached task embedding, labels kept through the pipeline."""

import pytest
import torch
from lerobot.processor import PolicyProcessorPipeline

from lerobot_policy_idagc.keys import TASK_EMBEDDING as TASK_EMBEDDING_KEY
from lerobot_policy_idagc.processor_idagc import TaskEmbeddingProcessorStep, make_idagc_pre_post_processors


def test_preprocessor_normalizes_windows_embeds_task_and_keeps_labels(
    synthetic_dataset_root, build_tiny_policy, load_training_batch
):
    policy, pre, _, meta = build_tiny_policy(synthetic_dataset_root)
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    batch = pre(dict(raw))
    force_stats = meta.stats["observation.force"]
    expected = (raw["observation.force"] - torch.as_tensor(force_stats["mean"]).float()) / (
        torch.as_tensor(force_stats["std"]).float() + 1e-8)
    torch.testing.assert_close(batch["observation.force"], expected)
    assert batch[TASK_EMBEDDING_KEY].shape == (8, 384)
    for key in ("intent.future", "intent.future_mask", "intent.mode"):
        torch.testing.assert_close(batch[key], raw[key])  # labels travel unnormalized
    # one embedding per distinct task string
    same = [i for i, t in enumerate(raw["task"]) if t == raw["task"][0]]
    other = [i for i, t in enumerate(raw["task"]) if t != raw["task"][0]]
    assert other, "the fixture batch should hold both tasks"
    torch.testing.assert_close(batch[TASK_EMBEDDING_KEY][same[-1]], batch[TASK_EMBEDDING_KEY][same[0]])
    assert (batch[TASK_EMBEDDING_KEY][other[0]] - batch[TASK_EMBEDDING_KEY][same[0]]).abs().max() > 1e-3


def test_saved_preprocessor_carries_the_embedding_cache(
    synthetic_dataset_root, build_tiny_policy, load_training_batch, task_strings, tmp_path
):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root)
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    before = pre(dict(raw))[TASK_EMBEDDING_KEY]
    pre.save_pretrained(tmp_path)
    loaded = PolicyProcessorPipeline.from_pretrained(tmp_path, config_filename="policy_preprocessor.json")
    step = next(s for s in loaded.steps if isinstance(s, TaskEmbeddingProcessorStep))
    assert set(step.tasks) == set(task_strings)
    torch.testing.assert_close(loaded(dict(raw))[TASK_EMBEDDING_KEY], before, rtol=0, atol=0)
    assert step._cache._model is None, "known tasks must not load the sentence model"


def test_missing_stats_are_an_error_naming_the_key(synthetic_dataset_root, build_tiny_policy):
    policy, _, _, meta = build_tiny_policy(synthetic_dataset_root)
    stats = {k: v for k, v in meta.stats.items() if k != "observation.human"}
    with pytest.raises(ValueError, match="observation.human"):
        make_idagc_pre_post_processors(policy.config, stats)


def test_missing_task_string_is_an_error(synthetic_dataset_root, build_tiny_policy, load_training_batch):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root)
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    raw.pop("task")
    with pytest.raises(ValueError, match="'task'"):
        pre(raw)
