"""Random-shift augmentation: a crop of the edge-padded view, on in training only."""

import pytest
import torch

from lerobot_policy_idagc.image_augment import random_shift

from .test_policy import _observation


def _offset_of(shifted: torch.Tensor, image: torch.Tensor, pad: int) -> tuple[int, int] | None:
    """The (row, col) offset at which `shifted` is a window of the edge-padded `image`, else None."""
    padded = torch.nn.functional.pad(image[None], (pad,) * 4, mode="replicate")[0]
    h, w = image.shape[-2:]
    for dy in range(2 * pad + 1):
        for dx in range(2 * pad + 1):
            if torch.equal(padded[:, dy:dy + h, dx:dx + w], shifted):
                return dy, dx
    return None


def test_each_view_is_a_window_of_its_edge_padded_self_at_its_own_offset():
    images = torch.rand(32, 3, 16, 20)
    shifted = random_shift(images, pad=3, generator=torch.Generator().manual_seed(0))
    assert shifted.shape == images.shape
    offsets = [_offset_of(s, image, 3) for s, image in zip(shifted, images)]
    assert None not in offsets
    assert len(set(offsets)) > 5  # per-image offsets, not one for the batch


def test_no_padding_is_the_identity():
    images = torch.rand(4, 3, 8, 8)
    assert random_shift(images, pad=0) is images


@pytest.mark.parametrize("pad", [0, 4])
def test_views_are_shifted_in_training_only(synthetic_dataset_root, build_tiny_policy, load_training_batch, pad):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root, image_shift_pad=pad, dropout=0.0)
    obs = pre(_observation(load_training_batch(synthetic_dataset_root, policy.config)[0]))
    network, views = policy.network, slice(1, 1 + len(policy.config.camera_keys))  # tokens after the task's
    with torch.no_grad():
        network.train()
        train_a, train_b = (network.encode_observation(obs)[:, views] for _ in range(2))
        network.eval()
        eval_a, eval_b = (network.encode_observation(obs)[:, views] for _ in range(2))
    assert torch.equal(eval_a, eval_b)
    assert torch.equal(train_a, train_b) == (pad == 0)
    assert torch.equal(train_a, eval_a) == (pad == 0)


def test_negative_padding_is_an_error(synthetic_dataset_root, build_tiny_policy):
    with pytest.raises(ValueError, match="image_shift_pad"):
        build_tiny_policy(synthetic_dataset_root, image_shift_pad=-1)
