"""The collaboration mode selects the HIE's past input X (paper, eq. 1).

Physical interaction: X = [x, xdot, f_h]; remote cooperation (and autonomous
work): X = [x, xdot], with the force slot zeroed so one input layer serves
every mode. x is the human track in both: while the hand holds the EE handle
that track is the handle's motion, and it is the signal the `intent.future`
label continues (the EE's own motion sits a fixed tool offset away from it).
Without a hand track (a robot that only logs its EE), the EE motion is x.
"""

import torch
from torch import Tensor

from .configuration_idagc import MODE_PHYSICAL


def gated_intent_input(mode: Tensor, track: Tensor, force: Tensor | None) -> Tensor:
    """mode (B,) int, track and force windows (B, T, 6) -> X (B, T, 12)."""
    physical = (mode == MODE_PHYSICAL).view(-1, 1, 1)
    zeros = torch.zeros_like(track)
    wrench = zeros if force is None else torch.where(physical, force, zeros)
    return torch.cat([track, wrench], dim=-1)
