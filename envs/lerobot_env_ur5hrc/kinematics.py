"""UR5 (CB3) DH kinematics, the tool-down frame, and rotation-vector helpers.

Orientation convention (data contract): an EE orientation R is stored as the
rotation vector r with R = exp([r]) @ R_TOOL_DOWN, i.e. r rotates the tool-down
orientation about *base-frame* axes (r = (0, 0, yaw) turns the gripper about the
vertical).
"""

import mujoco
import numpy as np

# Standard UR5 DH table: d, a, alpha per joint (metres, radians).
DH_D = np.array([0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823])
DH_A = np.array([0.0, -0.425, -0.39225, 0.0, 0.0, 0.0])
DH_ALPHA = np.array([np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0])

# Tool z points down (base -z), tool x along base x.
R_TOOL_DOWN = np.diag([1.0, -1.0, -1.0])


def dh_flange_pose(q: np.ndarray) -> np.ndarray:
    """4x4 pose of the flange in the base frame: prod_i Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)."""
    pose = np.eye(4)
    for qi, d, a, alpha in zip(q, DH_D, DH_A, DH_ALPHA, strict=True):
        cq, sq, ca, sa = np.cos(qi), np.sin(qi), np.cos(alpha), np.sin(alpha)
        link = np.array(
            [
                [cq, -sq * ca, sq * sa, a * cq],
                [sq, cq * ca, -cq * sa, a * sq],
                [0.0, sa, ca, d],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
        pose = pose @ link
    return pose


def rotvec_to_matrix(rotvec: np.ndarray) -> np.ndarray:
    """Rodrigues' formula (MuJoCo's C helpers: this runs every env step)."""
    rotvec = np.asarray(rotvec, dtype=np.float64)
    angle = float(np.sqrt(rotvec @ rotvec))
    if angle < 1e-12:
        return np.eye(3)
    quat, mat = np.zeros(4), np.zeros(9)
    mujoco.mju_axisAngle2Quat(quat, rotvec / angle, angle)
    mujoco.mju_quat2Mat(mat, quat)
    return mat.reshape(3, 3)


def matrix_to_rotvec(matrix: np.ndarray) -> np.ndarray:
    """Inverse of rotvec_to_matrix, angle in [0, pi]."""
    quat, rotvec = np.zeros(4), np.zeros(3)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(matrix, dtype=np.float64).ravel())
    if quat[0] < 0:  # same rotation, angle <= pi
        quat = -quat
    mujoco.mju_quat2Vel(rotvec, quat, 1.0)
    return rotvec


def tool_rotvec(ee_matrix: np.ndarray) -> np.ndarray:
    """EE orientation as a rotation vector relative to tool-down (base-frame axes)."""
    return matrix_to_rotvec(ee_matrix @ R_TOOL_DOWN.T)


def tool_matrix(rotvec: np.ndarray) -> np.ndarray:
    """EE orientation matrix from a rotation vector relative to tool-down."""
    return rotvec_to_matrix(rotvec) @ R_TOOL_DOWN


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b for 3-vectors; np.cross costs ~25x more on arrays this small (100 Hz hot path)."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])
