"""Robotiq-FT300-like 6-axis force/torque sensor between flange and gripper.

MuJoCo's force/torque sensors give the interaction wrench between the gripper
subtree and the sensor housing, which includes the gripper's own weight and
inertia. Like the real sensor's tool compensation, we remove both so the reading
is the *external* wrench on the tool (human hand, contacts, a held payload),
in the sensor frame, about the sensor origin:

    w_ext = w_int_sign * w_int - [m (a_com - g), c x m (a_com - g)]

(the rotational inertia term of the 0.7 kg gripper is neglected, and the COM
acceleration is that of the tool body's own COM). Then seeded
Gaussian noise is added in Python (MuJoCo's `noise` attribute is not applied to
sensordata) and the result saturates at the FT300 range, +-300 N / +-30 Nm.
"""

import mujoco
import numpy as np

FORCE_RANGE = 300.0  # N
TORQUE_RANGE = 30.0  # N m


class FTSensor:
    """Records the raw sensor state every controller tick (cheap copies) and turns a batch of ticks
    into readings at once, vectorised, when the env step ends (the readings are only observed then)."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, noise_std: tuple[float, float] = (0.1, 0.005),
                 max_ticks: int = 10):
        self.model, self.data = model, data
        self.site_id = model.site("ft_site").id
        self.body_id = model.site_bodyid[self.site_id]
        self.tool_mass = float(model.body_subtreemass[self.body_id])
        force_adr = model.sensor_adr[model.sensor("ft_force").id]
        torque_adr = model.sensor_adr[model.sensor("ft_torque").id]
        self._force_slice = slice(force_adr, force_adr + 3)
        self._torque_slice = slice(torque_adr, torque_adr + 3)
        self.noise_std = np.array([noise_std[0]] * 3 + [noise_std[1]] * 3)
        self.limits = np.array([FORCE_RANGE] * 3 + [TORQUE_RANGE] * 3)
        # Per tick: interaction wrench (6), tool COM acceleration incl. -g (6), site rotation (9), COM lever (3).
        self._raw = np.zeros((max_ticks, 24))
        self._acc = np.zeros(6)

    def record(self, tick: int) -> None:
        """Store what the reading of this tick needs (sensordata of the last physics step)."""
        d, raw = self.data, self._raw[tick]
        raw[0:3] = d.sensordata[self._force_slice]
        raw[3:6] = d.sensordata[self._torque_slice]
        # cacc-based acceleration includes -g: this is (a - g) at the tool body's COM, world frame.
        mujoco.mj_objectAcceleration(self.model, d, mujoco.mjtObj.mjOBJ_BODY, self.body_id, raw[6:12], 0)
        raw[12:21] = d.site_xmat[self.site_id]
        raw[21:24] = d.subtree_com[self.body_id] - d.site_xpos[self.site_id]

    def external_wrench(self, ticks: int) -> np.ndarray:
        """(ticks, 6) noise-free compensated wrench [f, tau] in the sensor frame, one row per recorded tick."""
        raw = self._raw[:ticks]
        rot_t = raw[:, 12:21].reshape(ticks, 3, 3).transpose(0, 2, 1)  # world -> sensor
        inertial_force = np.einsum("nij,nj->ni", rot_t, self.tool_mass * raw[:, 9:12])
        lever = np.einsum("nij,nj->ni", rot_t, raw[:, 21:24])
        wrench = np.empty((ticks, 6))
        # MuJoCo reports the wrench the tool subtree receives from its parent, in the site frame.
        wrench[:, :3] = inertial_force - raw[:, 0:3]
        wrench[:, 3:] = np.cross(lever, inertial_force) - raw[:, 3:6]
        return wrench

    def readings(self, ticks: int, noise: np.ndarray) -> np.ndarray:
        """Compensated, noisy (noise: standard-normal (ticks, 6)), saturated readings, sensor frame."""
        wrench = self.external_wrench(ticks) + self.noise_std * noise
        return np.clip(wrench, -self.limits, self.limits)
