"""How IDAGC acts: every inference-time rule for physical interaction and mode handling, in one place.

The network predicts a chunk of set-points and the collaboration mode; `Acting` turns them into what the
robot executes. In physical interaction (all three rules are `IDAGCConfig.acting` switches):
- intent set-point: the x, y, z set-point of chunk step k is where the HIE predicts the human's hand
  k / control_rate_hz + lookahead seconds ahead, less the hand-to-EE offset now (the hand holds the EE
  handle), the experts' rule with the predicted intent instead of the privileged one;
- compliance: every x, y, z set-point moves by the human's push over a stiffness, so the human can
  always override the policy (an admittance on top of the learned motion: where the policy goes where the
  human wants, the push is about zero and nothing changes);
- the newest chunk acts, not the temporal ensemble, which averages set-points predicted up to a chunk ago
  and so lags the human's push.
Elsewhere the action head's chunk and the ensemble act unchanged.
"""

import torch
from torch import Tensor

from .frames import sensor_to_base
from .keys import FORCE, MODE_PHYSICAL, STATE

FORCE_SAMPLES = 5  # newest 100 Hz samples averaged: 50 ms, the F/T noise down to ~0.05 N
DEADBAND_N = 0.5  # pushes below this are sensor noise, not intent
# A push beyond the F/T sensor's range (a Robotiq FT300 reads +-300 N) is a fault, not a human: compliance
# moves the set-point by at most this force over the stiffness.
FORCE_RANGE_N = 300.0


def human_push(units, force: Tensor, rotvec: Tensor) -> Tensor:
    """Normalized F/T window (B, T, 6) and EE rotation vector (B, 3) -> the push in the base frame (B, 3), N."""
    newest = units.wrench(force[:, -FORCE_SAMPLES:]).mean(dim=1, keepdim=True)
    return sensor_to_base(newest, rotvec)[:, 0, :3]


def compliance_offset(push: Tensor, stiffness: float) -> Tensor:
    """The set-point offset (B, 3) in metres: the push (B, 3) beyond the deadband, bounded by the sensor's
    range, over the stiffness (N/m)."""
    norm = push.norm(dim=-1, keepdim=True)
    beyond = (norm.clamp_max(FORCE_RANGE_N) - DEADBAND_N).clamp_min(0)
    return push / norm.clamp_min(1e-9) * beyond / stiffness


class Acting:
    """The acting rules of `config.acting` over a network's output (NetworkOutput), in that network's units."""

    def __init__(self, config):
        self.config = config

    def mode(self, network, out) -> Tensor:
        """(B,) the collaboration mode acted in: the one that gated the HIE, else the mode head's, else the
        configured default (a robot without a mode head), as the network chooses its gating mode."""
        return network.gating_mode(out.mode_logits, out.gating_mode, out.actions.shape[0], out.actions.device)

    def chunk(self, network, out, batch: dict[str, Tensor], mode: Tensor) -> Tensor:
        """The chunk (B, chunk, A), normalized, with its x, y, z set-points shaped in physical interaction."""
        acting = self.config.acting
        if acting.intent_setpoint_lookahead_s is None and acting.compliance_stiffness is None:
            return out.actions
        anchor = network.action_anchor
        pose = anchor.pose(batch[STATE])  # (B, n) the EE pose now, dataset units
        positions = anchor.denormalize(out.actions[..., :3])  # (B, chunk, 3) metres
        if acting.intent_setpoint_lookahead_s is not None:
            future = network.intent_frame.decode_future(out.intent.future, out.intent_anchor)  # (B, T_fut, 6)
            times = torch.arange(self.config.chunk_size, device=future.device) / acting.control_rate_hz
            steps = ((times + acting.intent_setpoint_lookahead_s) * self.config.intent_rate_hz).round().long() - 1
            offset = out.intent_anchor[:, :3] - pose[:, :3]
            positions = future[:, steps.clamp(0, future.shape[1] - 1), :3] - offset.unsqueeze(1)
        if acting.compliance_stiffness is not None:
            push = human_push(network.units, batch[FORCE], pose[:, 3:6])
            positions = positions + compliance_offset(push, acting.compliance_stiffness).unsqueeze(1)
        physical = (mode == MODE_PHYSICAL).view(-1, 1, 1)
        return torch.cat([torch.where(physical, anchor.normalize(positions), out.actions[..., :3]),
                          out.actions[..., 3:]], dim=-1)

    def action(self, ensembled: Tensor, chunk: Tensor, mode: Tensor) -> Tensor:
        """(B, A): the ensemble's action, or in physical interaction the newest chunk's first step."""
        if not self.config.acting.newest_chunk_in_physical:
            return ensembled
        return torch.where((mode == MODE_PHYSICAL).unsqueeze(-1), chunk[:, 0], ensembled)
