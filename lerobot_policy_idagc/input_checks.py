"""Bad input is caught where it enters, with an error that names the key and the fix.

Two places, because two things can only be seen there:
- `ObservationCheckStep`, the preprocessor's first step after batching, sees the raw values: camera views
  must be 3-channel images in [0, 1] of the size the policy was trained on, the 100 Hz windows must be
  obs_window samples long, and every value must be finite.
- `check_batch`, the start of `select_action`, sees what reaches the network however it was made: batched
  tensors, the batch size the ensemble holds, finite values. A NaN that reached the temporal ensemble
  would poison the next chunk_size actions.
"""

import logging
from dataclasses import dataclass
from typing import Any

import torch
from lerobot.configs.types import PipelineFeatureType, PolicyFeature
from lerobot.processor import EnvTransition, ProcessorStep, ProcessorStepRegistry, TransitionKey
from torch import Tensor

from . import keys

logger = logging.getLogger(__name__)
WINDOW_KEYS = (keys.FORCE, keys.MOTION, keys.HUMAN)


def _non_finite(name: str, value: Tensor) -> None:
    if value.is_floating_point() and not torch.isfinite(value).all():
        raise ValueError(f"IDAGC: '{name}' holds NaN or inf values ({int((~torch.isfinite(value)).sum())} of "
                         f"{value.numel()}): check the sensor or the code that fills it.")


@ProcessorStepRegistry.register(name="idagc_observation_check")
@dataclass
class ObservationCheckStep(ProcessorStep):
    """The raw observation matches what the policy was trained on (shapes from its input features)."""

    image_shape: list[int] | None = None  # (C, H, W) of every view
    obs_window: int = 50
    resizes: bool = False  # the vision encoder resizes views itself (image_resize): any size will do

    def __post_init__(self):
        self._said_resize = False

    def __call__(self, transition: EnvTransition) -> EnvTransition:
        for key, value in (transition.get(TransitionKey.OBSERVATION) or {}).items():
            if not isinstance(value, Tensor):
                continue
            _non_finite(key, value)
            if key.startswith("observation.images."):
                self._check_image(key, value)
            elif key in WINDOW_KEYS and tuple(value.shape[-2:]) != (self.obs_window, 6):
                raise ValueError(f"IDAGC: '{key}' has shape {tuple(value.shape)}, the policy reads windows of "
                                 f"({self.obs_window}, 6): pass --env.obs_window={self.obs_window}.")
        return transition

    def _check_image(self, key: str, image: Tensor) -> None:
        if image.ndim != 4 or image.shape[1] != 3:
            raise ValueError(f"IDAGC: '{key}' has shape {tuple(image.shape)}; a view must be (B, 3, H, W), RGB.")
        if image.is_floating_point() and (image.min() < 0 or image.max() > 1):
            raise ValueError(f"IDAGC: '{key}' has values in [{image.min():.3g}, {image.max():.3g}]; views must "
                             "lie in [0, 1] (uint8 pixels divided by 255, as LeRobot's env processor does).")
        expected = tuple(self.image_shape or image.shape[1:])
        if tuple(image.shape[1:]) == expected:
            return
        if self.resizes:
            if not self._said_resize:
                self._said_resize = True
                logger.info("IDAGC: '%s' is %s, the policy trained on %s; its vision encoder resizes the views.",
                            key, tuple(image.shape[1:]), expected)
            return
        raise ValueError(f"IDAGC: '{key}' is {image.shape[2]}x{image.shape[3]}, the policy was trained on "
                         f"{expected[1]}x{expected[2]}: pass --env.image_size={expected[1]}.")

    def get_config(self) -> dict[str, Any]:
        return {"image_shape": self.image_shape, "obs_window": self.obs_window, "resizes": self.resizes}

    def transform_features(
        self, features: dict[PipelineFeatureType, dict[str, PolicyFeature]]
    ) -> dict[PipelineFeatureType, dict[str, PolicyFeature]]:
        return features


def check_batch(batch: dict[str, Tensor], queued_batch_size: int | None) -> None:
    """Before the network and the ensemble: batched, finite inputs of the batch size the ensemble holds."""
    state = next((batch[k] for k in (keys.STATE, *WINDOW_KEYS) if k in batch), None)
    images = [v for k, v in batch.items() if k.startswith("observation.images.")]
    if (state is not None and state.ndim < 2) or any(image.ndim != 4 for image in images):
        raise ValueError("IDAGC.select_action needs batched observations (a leading batch dimension): run the "
                         "policy's preprocessor, which adds it, or add it with tensor[None].")
    for key, value in batch.items():
        if key.startswith("observation.") and isinstance(value, Tensor):
            _non_finite(key, value)
    size = (state if state is not None else images[0]).shape[0]
    if queued_batch_size is not None and size != queued_batch_size:
        raise ValueError(f"IDAGC: the batch size changed from {queued_batch_size} to {size} without "
                         "policy.reset(): call reset() at every episode start (it clears the action ensemble).")
