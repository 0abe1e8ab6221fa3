"""Compliance in physical interaction: the human can always override the policy's set-point.

Acting only. The x, y, z set-points move by deadband(f) / stiffness, with f the human's push on
the EE in the base frame: the mean of the newest F/T samples, rotated out of the sensor frame (the
tool frame) with the EE orientation from the state. Where the policy already goes where the human
wants, f is about zero and nothing changes; where it does not, the push moves the set-point, an
admittance on top of the learned motion (the imitation's errors are what the human feels).
"""

import torch
from torch import Tensor, nn

from .dataset_stats import mean_std

FORCE_SAMPLES = 5  # newest 100 Hz samples averaged: 50 ms, the F/T noise down to ~0.05 N
DEADBAND_N = 0.5  # pushes below this are sensor noise, not intent
R_TOOL_DOWN = torch.diag(torch.tensor([1.0, -1.0, -1.0]))  # the data contract's rotations are relative to it


def rotvec_to_matrix(rotvec: Tensor) -> Tensor:
    """(B, 3) rotation vectors -> (B, 3, 3) matrices (Rodrigues)."""
    angle = rotvec.norm(dim=-1, keepdim=True).clamp_min(1e-9)
    x, y, z = (rotvec / angle).unbind(-1)
    zero = torch.zeros_like(x)
    cross = torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], dim=-1).view(-1, 3, 3)
    angle = angle.unsqueeze(-1)
    eye = torch.eye(3, dtype=rotvec.dtype, device=rotvec.device)
    return eye + angle.sin() * cross + (1 - angle.cos()) * cross @ cross


class Compliance(nn.Module):
    """Buffers: the force window's mean/std, to undo the preprocessor's normalization. Every policy that reads
    the force saves them, so the switch can be turned on at acting time for a checkpoint trained without it."""

    def __init__(self, dataset_stats: dict | None, force_key: str):
        super().__init__()
        mean, std = mean_std(dataset_stats, force_key, slice(-6, None)) or (torch.zeros(6), torch.ones(6))
        self.register_buffer("force_mean", mean.clone())
        self.register_buffer("force_std", std.clone())

    def push(self, force: Tensor, rotvec: Tensor) -> Tensor:
        """Normalized F/T window (B, T, 6) and EE rotation vector (B, 3) -> the push in the base frame (B, 3), N."""
        newest = (force[:, -FORCE_SAMPLES:] * self.force_std + self.force_mean)[..., :3].mean(dim=1)
        rotation = rotvec_to_matrix(rotvec) @ R_TOOL_DOWN.to(rotvec)
        return (rotation @ newest.unsqueeze(-1)).squeeze(-1)

    def forward(self, force: Tensor, rotvec: Tensor, stiffness: float) -> Tensor:
        """The set-point offset (B, 3) in metres: the push beyond the deadband over the stiffness (N/m)."""
        if stiffness <= 0:
            raise ValueError(f"physical_compliance_stiffness must be positive (N/m), got {stiffness}")
        push = self.push(force, rotvec)
        norm = push.norm(dim=-1, keepdim=True)
        return push * (1 - DEADBAND_N / norm.clamp_min(1e-9)).clamp_min(0) / stiffness
