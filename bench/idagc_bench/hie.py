"""The trained IDAGC's human intent encoder as a Table II predictor.

Unlike the baselines it is trained by `lerobot-train` with the whole policy, so
`fit` does nothing; it predicts from full dataset frames (through the saved
preprocessor, with the mode head choosing the HIE input, as at inference).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch.utils.data import DataLoader, Subset

from .intent_data import IntentSet


class HIEPredictor:
    def __init__(self, checkpoint: str | Path, repo_id: str, root: str | Path, device: str = "cpu",
                 n_samples: int = 20, batch_size: int = 64, gate_with_label: bool = False):
        """`gate_with_label`: the `intent.mode` label selects the HIE's input instead of the mode head, so the
        HIE is scored apart from the mode head, gated as the baselines are."""
        from lerobot.datasets.lerobot_dataset import LeRobotDataset
        from lerobot.processor import PolicyProcessorPipeline

        from lerobot_policy_idagc.modeling_idagc import IDAGCPolicy

        self.policy = IDAGCPolicy.from_pretrained(str(checkpoint)).to(device).eval()
        self.preprocessor = PolicyProcessorPipeline.from_pretrained(
            str(checkpoint), config_filename="policy_preprocessor.json",
            overrides={"device_processor": {"device": device}},
        )
        self.dataset = LeRobotDataset(repo_id, root=root)
        self.n_samples, self.batch_size, self.gate_with_label = n_samples, batch_size, gate_with_label
        self._cache: dict[bytes, np.ndarray] = {}

    def fit(self, X, Y, mask=None):
        return self

    @torch.no_grad()
    def _samples(self, data: IntentSet) -> np.ndarray:
        key = data.index.tobytes()
        if key not in self._cache:
            loader = DataLoader(Subset(self.dataset, data.index.tolist()), batch_size=self.batch_size)
            chunks = []
            for batch in loader:
                mode = batch["intent.mode"].reshape(-1) if self.gate_with_label else None
                futures = self.policy.predict_intent(self.preprocessor(batch), n_samples=self.n_samples, mode=mode)
                chunks.append(futures.float().cpu().numpy())  # (B, K, T, 6)
            self._cache[key] = np.concatenate(chunks).transpose(1, 0, 2, 3)  # (K, N, T, 6)
        return self._cache[key]

    def predict_frames(self, data: IntentSet) -> np.ndarray:
        return self._samples(data).mean(axis=0)

    def sample_frames(self, data: IntentSet, k: int) -> np.ndarray:
        return self._samples(data)[:k]
