"""The HIE's frame: the future relative to the track's newest sample.

The future Y is predicted as the displacement from a reference trajectory
starting at the track's newest sample (scaled by `position_scale`, metres),
and the past X's positions are expressed as displacements from that sample.
This makes the intent model translation invariant, and keeps millimetre errors
visible to the loss: in dataset-normalized absolute units 1 mm is under 1% of
a standard deviation of the hand's workspace position.

The reference is the constant-velocity extrapolation of the newest sample
(position and velocity), so the HIE learns only how the human departs from it:
near-term accuracy comes for free (extrapolation is hard to beat at 0.1 s), and
the model's capacity goes to intent changes. Velocity residuals are scaled by
the future label's velocity std; the past keeps the preprocessor's dataset
normalization.

Position residuals are in units that grow linearly with the horizon: step k of
T is in k / T * `position_scale`, as a departure from the reference grows. With
one unit for every step, the jointly trained HIE's short-horizon error was 23 mm
at 0.1 s against 3 mm for the reference alone; in growing units a unit output is
0.5 mm at 10 ms, so the near term stays close to the reference.
"""

import torch
from torch import Tensor

from .frames import sensor_to_base
from .units import DatasetUnits


class IntentFrame:
    """The HIE's units, from the track's and the future label's statistics (DatasetUnits)."""

    def __init__(self, units: DatasetUnits, position_scale: float, rate_hz: float = 100.0):
        if position_scale <= 0:
            raise ValueError(f"intent_position_scale must be positive, got {position_scale}")
        if rate_hz <= 0:
            raise ValueError(f"intent_rate_hz must be positive, got {rate_hz}")
        self.units, self.position_scale, self.rate_hz = units, position_scale, rate_hz

    def anchor(self, past: Tensor) -> Tensor:
        """Newest track sample [x, xdot] in metres and m/s, (B, 6), from the normalized past (B, T, C >= 6)."""
        return past[:, -1, :6] * self.units.track_std + self.units.track_mean

    def reference(self, anchor: Tensor, steps: int) -> Tensor:
        """Anchor (..., B, 6) -> the constant-velocity future (..., B, steps, 6) the model's output is relative to."""
        position, velocity = anchor[..., None, :3], anchor[..., None, 3:6]
        t = torch.arange(1, steps + 1, device=anchor.device, dtype=anchor.dtype).unsqueeze(-1) / self.rate_hz
        return torch.cat([position + t * velocity, velocity.expand(*anchor.shape[:-1], steps, 3)], -1)

    def base_frame_force(self, force: Tensor, rotvec: Tensor) -> Tensor:
        """Normalized F/T window (B, T, 6) in the sensor frame, EE rotation vector (B, 3) -> f_h in the base
        frame, the frame of the motion it predicts, in units of the mean force (torque) std: one scale per
        three axes, so a rotation does not change a push's size."""
        wrench = sensor_to_base(self.units.wrench(force), rotvec)
        scale = torch.cat([self.units.force_std[:3].mean().expand(3), self.units.force_std[3:].mean().expand(3)])
        return wrench / scale

    def past(self, past: Tensor) -> Tensor:
        """(B, T, C) normalized -> the same with positions as scaled displacements from the newest one."""
        positions = (past[..., :3] - past[:, -1:, :3]) * self.units.track_std[:3] / self.position_scale
        return torch.cat([positions, past[..., 3:]], dim=-1)

    def position_units(self, steps: int, like: Tensor) -> Tensor:
        """(steps, 1) metres per model unit of each future step's position residual."""
        k = torch.arange(1, steps + 1, device=like.device, dtype=like.dtype).unsqueeze(-1)
        return k / steps * self.position_scale

    def encode_future(self, future: Tensor, anchor: Tensor) -> Tensor:
        """(B, T, 6) metres, m/s, with the anchor (B, 6) -> model units."""
        steps = future.shape[-2]
        residual = future - self.reference(anchor, steps)
        return torch.cat([residual[..., :3] / self.position_units(steps, future),
                          residual[..., 3:] / self.units.future_std[3:]], -1)

    def decode_future(self, y: Tensor, anchor: Tensor) -> Tensor:
        """Model units (..., B, T, 6) with the anchor (..., B, 6) -> metres, m/s."""
        steps = y.shape[-2]
        scaled = torch.cat([y[..., :3] * self.position_units(steps, y), y[..., 3:] * self.units.future_std[3:]], -1)
        return scaled + self.reference(anchor, steps)
