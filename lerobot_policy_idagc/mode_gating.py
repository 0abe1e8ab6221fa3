"""The collaboration mode selects the HIE's past input X (paper, eq. 1).

Physical interaction: X = [x, xdot, f_h] of the end effector, coupled to the hand.
Remote cooperation (and autonomous work): X = [x, xdot] of the tracked hand, with
the force slot zeroed so one input layer serves both modes.
"""

import torch
from torch import Tensor

from .configuration_idagc import MODE_PHYSICAL


def gated_intent_input(mode: Tensor, motion: Tensor, human: Tensor | None, force: Tensor | None) -> Tensor:
    """mode (B,) int, windows (B, T, 6) -> X (B, T, 12). Missing human track falls back to the EE motion."""
    physical = (mode == MODE_PHYSICAL).view(-1, 1, 1)
    zeros = torch.zeros_like(motion)
    force = zeros if force is None else force
    track = motion if human is None else human
    kinematics = torch.where(physical, motion, track)
    wrench = torch.where(physical, force, zeros)
    return torch.cat([kinematics, wrench], dim=-1)
