"""Robotiq-FT300-like 6-axis force/torque sensor between flange and gripper.

MuJoCo's force/torque sensors give the interaction wrench between the gripper
subtree and the sensor housing, which includes the gripper's own weight and
inertia. Like the real sensor's tool compensation, we remove both so the reading
is the *external* wrench on the tool (human hand, contacts, a held payload),
in the sensor frame, about the sensor origin:

    w_ext = w_int_sign * w_int - [m (a_com - g), c x m (a_com - g)]

(the rotational inertia term of the 0.7 kg gripper is neglected). Then seeded
Gaussian noise is added in Python (MuJoCo's `noise` attribute is not applied to
sensordata) and the result saturates at the FT300 range, +-300 N / +-30 Nm.
"""

import mujoco
import numpy as np

from .kinematics import cross3

FORCE_RANGE = 300.0  # N
TORQUE_RANGE = 30.0  # N m


class FTSensor:
    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, noise_std: tuple[float, float] = (0.1, 0.005)):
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
        self._acc = np.zeros(6)
        self.reading = np.zeros(6)

    def external_wrench(self) -> np.ndarray:
        """Noise-free compensated wrench [f, tau] in the sensor frame (needs sensordata of the last step)."""
        d = self.data
        site_mat = d.site_xmat[self.site_id].reshape(3, 3)
        # cacc-based acceleration includes -g, so this is (a - g) at the subtree COM, world frame.
        com = d.subtree_com[self.body_id]
        mujoco.mj_objectAcceleration(self.model, d, mujoco.mjtObj.mjOBJ_BODY, self.body_id, self._acc, 0)
        # mj_objectAcceleration reports at the body's COM frame origin (xipos); close enough to subtree COM.
        inertial_force_world = self.tool_mass * self._acc[3:]
        inertial_force = site_mat.T @ inertial_force_world
        lever = site_mat.T @ (com - d.site_xpos[self.site_id])
        wrench = np.empty(6)
        # MuJoCo reports the force the child subtree receives from its parent, in the site frame.
        wrench[:3] = inertial_force - d.sensordata[self._force_slice]
        wrench[3:] = cross3(lever, inertial_force) - d.sensordata[self._torque_slice]
        return wrench

    def measure(self, noise: np.ndarray) -> np.ndarray:
        """Compensated, noisy (noise: standard-normal (6,)), saturated reading, sensor frame."""
        wrench = self.external_wrench()
        wrench += self.noise_std * noise
        np.clip(wrench, -self.limits, self.limits, out=self.reading)
        return self.reading
