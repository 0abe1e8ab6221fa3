"""Run a saved LeRobot policy checkpoint in-process, one simulator observation at a time.

The same chain as `lerobot-eval` (lerobot/scripts/lerobot_eval.py, `rollout`):
env observation, batched as a one-env vector env would -> `preprocess_observation`
-> add `task` -> the env's processors (identity for `ur5_hrc`) -> the
checkpoint's saved preprocessor -> `policy.select_action` -> saved postprocessor
-> env postprocessor -> action.
Call `reset()` at every episode start: it clears the policy's action queue and
temporal ensembler, as `rollout` does.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from lerobot.configs.policies import PreTrainedConfig
from lerobot.envs.utils import preprocess_observation
from lerobot.policies.factory import get_policy_class, make_pre_post_processors
from lerobot.utils.import_utils import register_third_party_plugins

from lerobot_env_ur5hrc.lerobot_config import UR5HRCEnvConfig


class PolicyRunner:
    def __init__(self, checkpoint: str | Path, device: str = "cpu", config_overrides: dict | None = None):
        """`config_overrides`: policy config fields to change for acting (e.g. an inference-only switch), a
        nested one named with dots (`acting.compliance_stiffness`)."""
        checkpoint = Path(checkpoint)
        if not (checkpoint / "config.json").is_file():
            raise FileNotFoundError(f"{checkpoint} is not a saved policy (no config.json): pass a "
                                    "checkpoints/<step>/pretrained_model directory of lerobot-train")
        register_third_party_plugins()  # saved configs and processor steps of plugin policies resolve by name
        self.config = PreTrainedConfig.from_pretrained(checkpoint)
        self.config.device = device
        for name, value in (config_overrides or {}).items():
            *parents, leaf = name.split(".")
            target = self.config
            for parent in parents:
                target = getattr(target, parent, None)
            if target is None or not hasattr(target, leaf):
                raise AttributeError(f"{self.config.type} config has no field {name!r}")
            setattr(target, leaf, value)
        self.policy = get_policy_class(self.config.type).from_pretrained(checkpoint, config=self.config)
        self.policy.to(device).eval()
        self.preprocessor, self.postprocessor = make_pre_post_processors(
            self.config, pretrained_path=str(checkpoint),
            preprocessor_overrides={"device_processor": {"device": device}},
        )
        self.env_preprocessor, self.env_postprocessor = UR5HRCEnvConfig(
            image_size=self.image_size or 128, render_cameras=self.needs_cameras).get_env_processors()

    @property
    def needs_cameras(self) -> bool:
        return any(k.startswith("observation.images.") for k in self.config.input_features)

    @property
    def image_size(self) -> int | None:
        """The square camera size the policy was trained on (None without cameras)."""
        features = self.config.input_features
        shapes = {tuple(f.shape[-2:]) for k, f in features.items() if k.startswith("observation.images.")}
        if not shapes:
            return None
        if len(shapes) != 1 or len(set(next(iter(shapes)))) != 1:
            raise ValueError(f"the simulator renders square cameras of one size, the policy wants {sorted(shapes)}")
        return next(iter(shapes))[0]

    @property
    def has_mode_head(self) -> bool:
        """Whether the policy predicts the collaboration mode (IDAGC with its mode head; not ACT or BAKU)."""
        return bool(getattr(self.config, "use_mode_head", False)) and hasattr(self.policy, "predict_mode")

    def reset(self) -> None:
        self.policy.reset()

    def __call__(self, observation: dict, task: str) -> np.ndarray:
        """One env observation (unbatched dict, as `env.step` returns it) -> the (7,) action."""
        return self.act(observation, task)[0]

    @torch.no_grad()
    def act(self, observation: dict, task: str, with_mode: bool = False) -> tuple[np.ndarray, int | None]:
        """The (7,) action and, `with_mode` and a mode head given, the mode it predicts (0 autonomous, 1 remote,
        2 physical; None otherwise): one more encoder pass, so only on request."""
        batch = self.policy_batch(observation, task)
        mode = int(self.policy.predict_mode(batch)[0]) if with_mode and self.has_mode_head else None
        action = self.postprocessor(self.policy.select_action(batch))
        action = self.env_postprocessor({"action": action})["action"]
        return action.to("cpu").numpy()[0], mode

    def policy_batch(self, observation: dict, task: str) -> dict:
        """One env observation and its task -> the preprocessed batch of one the policy reads."""
        missing = [k for k in self.config.input_features if k not in self._expected_keys(observation)]
        if missing:
            raise ValueError(f"the policy needs {missing}, the observation has keys {sorted(observation)} "
                             "(make the env with render_cameras=True and the policy's image_size?)")
        batch = preprocess_observation(_as_batch_of_one(observation))
        batch["task"] = [task]
        return self.preprocessor(self.env_preprocessor(batch))

    @staticmethod
    def _expected_keys(observation: dict) -> set[str]:
        """The policy keys `preprocess_observation` makes of this observation."""
        keys = {f"observation.images.{cam}" for cam in observation.get("pixels", {})}
        keys |= {"observation.state" if k == "agent_pos" else f"observation.{k}" for k in observation if k != "pixels"}
        return keys


def _as_batch_of_one(observation: dict) -> dict:
    """Add the leading env axis a vector env gives: `preprocess_observation` adds it only to 1-D arrays,
    so the (T, 6) sensor windows would otherwise lose their batch dimension."""
    return {k: _as_batch_of_one(v) if isinstance(v, dict) else np.asarray(v)[None] for k, v in observation.items()}
