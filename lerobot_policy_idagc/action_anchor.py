"""Actions predicted as offsets from the robot's current pose (state-anchored actions).

The action is an absolute impedance set-point. Regressed directly, an
undertrained policy outputs set-points near the dataset's mean pose, and the
impedance controller then pulls the arm (and the human holding it) towards that
pose. Anchored, the network predicts `action - pose(state)`, so an untrained head
holds the arm where it is, and what it learns is the motion, which is what
differs between frames.

The anchor of action dimension i is state dimension `state_indices[i]`
(the data contract: action x, y, z, rx, ry, rz <- state ee_x .. ee_rz).
A dimension the dataset never varies (std below MIN_STD, e.g. a roll the
expert always commands as 0) stays absolute (normalized): LeRobot's
normalizer maps it to 0, and an offset from a noisy measured pose would be
divided by ~0.
"""

import torch
from torch import Tensor

from .units import DatasetUnits

MIN_STD = 1e-3  # m or rad: below this an action dimension is constant in the data


class ActionAnchor:
    """The head predicts the offset of chunk step k (0-based) in units of (k + 1) * offset_scales[i]
    (dataset units: m, rad): a step's offset grows with its distance in time, and in these units a
    centimetre of motion is of order 1 for the loss, where in the action's normalization (its std over
    the workspace) it would be a few hundredths.
    """

    def __init__(self, units: DatasetUnits, state_indices: list[int], offset_scales: list[float]):
        if len(offset_scales) != len(state_indices) or min(offset_scales, default=1.0) <= 0:
            raise ValueError(f"action_offset_scales needs one positive unit per anchored dimension "
                             f"({len(state_indices)}), got {list(offset_scales)}")
        self.units = units
        self.state_indices = list(state_indices)
        self.offset_scales = torch.tensor(offset_scales, dtype=torch.float32)

    def pose(self, state: Tensor) -> Tensor:
        """Normalized state (B, S) -> the current pose in dataset units (B, n)."""
        return state[:, self.state_indices] * self.units.state_std + self.units.state_mean

    def normalize(self, values: Tensor) -> Tensor:
        """Set-points in dataset units (..., k <= n) of the first k action dimensions -> normalized units."""
        k = values.shape[-1]
        return (values - self.units.action_mean[:k]) / self.units.action_std[:k]

    def denormalize(self, values: Tensor) -> Tensor:
        """The inverse of `normalize`."""
        k = values.shape[-1]
        return values * self.units.action_std[:k] + self.units.action_mean[:k]

    def _frame(self, state: Tensor, chunk: int) -> tuple[Tensor, Tensor, Tensor]:
        """(anchored mask (n,), current pose (B, 1, n) and head unit per step (chunk, n), normalized units)."""
        action_std = self.units.action_std
        anchored = action_std > MIN_STD
        std = torch.where(anchored, action_std, torch.ones_like(action_std))
        steps = torch.arange(1, chunk + 1, device=state.device, dtype=state.dtype).unsqueeze(-1)
        return anchored, self.normalize(self.pose(state)).unsqueeze(1), steps * self.offset_scales.to(state) / std

    def __call__(self, head: Tensor, state: Tensor) -> Tensor:
        """Head output (B, chunk, A) -> normalized actions: the anchored dimensions as pose + offset."""
        n = len(self.state_indices)
        anchored, pose, unit = self._frame(state, head.shape[1])
        first = torch.where(anchored, pose + head[..., :n] * unit, head[..., :n])
        return torch.cat([first, head[..., n:]], dim=-1)

    def head_units(self, actions: Tensor, state: Tensor) -> Tensor:
        """The inverse: normalized actions (B, chunk, A) -> what the head should output (the BC target)."""
        n = len(self.state_indices)
        anchored, pose, unit = self._frame(state, actions.shape[1])
        first = torch.where(anchored, (actions[..., :n] - pose) / unit, actions[..., :n])
        return torch.cat([first, actions[..., n:]], dim=-1)
