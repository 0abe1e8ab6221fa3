"""Actions predicted as offsets from the robot's current pose (state-anchored actions).

The action is an absolute impedance set-point. Regressed directly, an
undertrained policy outputs set-points near the dataset's mean pose, and the
impedance controller then pulls the arm (and the human holding it) towards that
pose. Anchored, the network predicts `action - pose(state)` in the same
normalized units, so an untrained head holds the arm where it is, and what it
learns is the motion, which is what differs between frames.

The anchor of action dimension i is state dimension `state_indices[i]`
(the data contract: action x, y, z, rx, ry, rz <- state ee_x .. ee_rz).
A dimension the dataset never varies (std below MIN_STD, e.g. a roll the
expert always commands as 0) stays absolute: LeRobot's normalizer maps it to
0, and an offset from a noisy measured pose would be divided by ~0.
"""

import torch
from torch import Tensor, nn

MIN_STD = 1e-3  # m or rad: below this an action dimension is constant in the data


def _mean_std(dataset_stats: dict | None, key: str, index: list[int]) -> tuple[Tensor, Tensor] | None:
    stats = (dataset_stats or {}).get(key)
    if stats is None or "mean" not in stats or "std" not in stats:
        return None
    mean = torch.as_tensor(stats["mean"], dtype=torch.float32).reshape(-1)[index]
    std = torch.as_tensor(stats["std"], dtype=torch.float32).reshape(-1)[index]
    return mean, std


class ActionAnchor(nn.Module):
    """Buffers (saved with the policy): the anchored state and action dimensions' mean/std."""

    def __init__(self, dataset_stats: dict | None, state_key: str, action_key: str, state_indices: list[int]):
        super().__init__()
        self.state_indices = list(state_indices)
        n = len(self.state_indices)
        identity = (torch.zeros(n), torch.ones(n))  # replaced by the saved buffers when loading
        state = _mean_std(dataset_stats, state_key, self.state_indices) or identity
        action = _mean_std(dataset_stats, action_key, list(range(n))) or identity
        self.register_buffer("state_mean", state[0].clone())
        self.register_buffer("state_std", state[1].clone())
        self.register_buffer("action_mean", action[0].clone())
        self.register_buffer("action_std", action[1].clone())

    def anchor(self, state: Tensor) -> Tensor:
        """Normalized state (B, S) -> the current pose in normalized action units (B, n)."""
        pose = state[:, self.state_indices] * self.state_std + self.state_mean
        anchored = self.action_std > MIN_STD
        return torch.where(anchored, (pose - self.action_mean) / self.action_std, torch.zeros_like(pose))

    def forward(self, offsets: Tensor, state: Tensor) -> Tensor:
        """Head output (B, chunk, A) -> normalized actions: the anchored dimensions shifted by the pose."""
        n = len(self.state_indices)
        anchored = offsets[..., :n] + self.anchor(state).unsqueeze(1)
        return torch.cat([anchored, offsets[..., n:]], dim=-1)
