"""The F/T sensor's frame and the robot base frame (the data contract: EE rotations are relative to the
tool pointing down)."""

import torch
from torch import Tensor

R_TOOL_DOWN = torch.diag(torch.tensor([1.0, -1.0, -1.0]))


def rotvec_to_matrix(rotvec: Tensor) -> Tensor:
    """(B, 3) rotation vectors -> (B, 3, 3) matrices (Rodrigues)."""
    angle = rotvec.norm(dim=-1, keepdim=True).clamp_min(1e-9)
    x, y, z = (rotvec / angle).unbind(-1)
    zero = torch.zeros_like(x)
    cross = torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], dim=-1).view(-1, 3, 3)
    angle = angle.unsqueeze(-1)
    eye = torch.eye(3, dtype=rotvec.dtype, device=rotvec.device)
    return eye + angle.sin() * cross + (1 - angle.cos()) * cross @ cross


def sensor_to_base(wrench: Tensor, rotvec: Tensor) -> Tensor:
    """Wrenches (B, T, 6) [f, tau] in the sensor frame, EE rotation vectors (B, 3) -> the same in the base frame.

    One orientation for the whole window (the EE's now): over the half-second window the wrist turns little.
    """
    rotation = (rotvec_to_matrix(rotvec) @ R_TOOL_DOWN.to(rotvec)).unsqueeze(1)  # (B, 1, 3, 3)
    force, torque = wrench[..., :3].unsqueeze(-1), wrench[..., 3:6].unsqueeze(-1)
    return torch.cat([(rotation @ force).squeeze(-1), (rotation @ torque).squeeze(-1)], dim=-1)
