"""100 Hz Cartesian impedance controller with reference limiting.

tau = J^T [K (x_ref - x) - D xdot] + bias(q, qdot) + joint-speed limiter

* Reference limiting: the set-point is clipped to `max_reference_step` (position)
  and `max_reference_angle` (orientation) from the current pose, so a far set-point
  never produces more than K * limit of spring force: stiff gains stay compliant
  and the arm moves at a bounded speed (about K * limit / D).
* Force limit: the Cartesian wrench is clipped to `max_force` / `max_torque`.
* Joint-speed limit: MuJoCo enforces none, so joints above `speed_soft_limit`
  get a braking torque, which keeps |qdot| under the UR5's 180 deg/s.
* bias = MuJoCo's qfrc_bias (gravity + Coriolis): the UR controller's model-based
  compensation. Payloads held in the gripper are not compensated (they show up as
  a small static sag, as on the real arm).
"""

from dataclasses import dataclass

import mujoco
import numpy as np

JOINT_SPEED_LIMIT = np.pi  # rad/s, UR5 datasheet 180 deg/s


@dataclass(frozen=True)
class ImpedanceGains:
    stiffness: float = 1500.0  # N/m
    damping: float = 120.0  # N s/m
    rot_stiffness: float = 60.0  # N m/rad
    rot_damping: float = 4.0  # N m s/rad
    max_reference_step: float = 0.05  # m
    max_reference_angle: float = 0.3  # rad
    max_force: float = 80.0  # N
    max_torque: float = 12.0  # N m
    speed_soft_limit: float = 0.8 * JOINT_SPEED_LIMIT  # rad/s, braking starts here
    speed_brake_gain: float = 60.0  # N m s/rad


class CartesianImpedanceController:
    """Computes joint torques; scratch arrays are preallocated (this runs at 100 Hz in Python)."""

    def __init__(self, gains: ImpedanceGains, torque_limits: np.ndarray):
        self.gains = gains
        self.torque_limits = torque_limits
        self._stiffness = np.array([gains.stiffness] * 3 + [gains.rot_stiffness] * 3)
        self._damping = np.array([gains.damping] * 3 + [gains.rot_damping] * 3)
        self.wrench = np.zeros(6)  # last commanded EE wrench [f_r, m_r], base frame
        self._error = np.zeros(6)
        self._quat_cur = np.zeros(4)
        self._quat_err = np.zeros(4)

    def torques(self, ee_pos, ee_mat, twist, jac, qvel, bias, target_pos, target_quat) -> np.ndarray:
        """ee_mat (9,), twist (6,) = [v, w], jac (6, 6) = [Jp; Jr] of the arm joints, base frame."""
        g = self.gains
        err = self._error
        np.subtract(target_pos, ee_pos, out=err[:3])
        dist = np.sqrt(err[:3] @ err[:3])
        if dist > g.max_reference_step:
            err[:3] *= g.max_reference_step / dist
        # Orientation error as a rotation vector: log(q_ref * q_cur^-1), base frame.
        mujoco.mju_mat2Quat(self._quat_cur, ee_mat)
        mujoco.mju_negQuat(self._quat_cur, self._quat_cur)
        mujoco.mju_mulQuat(self._quat_err, target_quat, self._quat_cur)
        if self._quat_err[0] < 0:
            self._quat_err *= -1.0
        mujoco.mju_quat2Vel(err[3:], self._quat_err, 1.0)
        angle = np.sqrt(err[3:] @ err[3:])
        if angle > g.max_reference_angle:
            err[3:] *= g.max_reference_angle / angle

        wrench = self.wrench
        np.multiply(self._stiffness, err, out=wrench)
        wrench -= self._damping * twist
        fnorm = np.sqrt(wrench[:3] @ wrench[:3])
        if fnorm > g.max_force:
            wrench[:3] *= g.max_force / fnorm
        mnorm = np.sqrt(wrench[3:] @ wrench[3:])
        if mnorm > g.max_torque:
            wrench[3:] *= g.max_torque / mnorm

        tau = jac.T @ wrench
        tau += bias
        excess = np.abs(qvel) - g.speed_soft_limit
        if excess.max() > 0:
            tau -= g.speed_brake_gain * np.sign(qvel) * np.maximum(excess, 0.0)
        if (np.abs(tau) > self.torque_limits).any():
            np.clip(tau, -self.torque_limits, self.torque_limits, out=tau)
        return tau
