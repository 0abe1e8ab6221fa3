"""The two pHRI baselines of the paper's Fig. 5, as controllers: observation -> 7-D action.

Both read only what a real UR5 would give them: the wrist F/T window, the EE
motion window and the state (`agent_pos`); role switching also gets the task's
target position. The action is the set-point of the simulator's 100 Hz
impedance controller (K = 1500 N/m), see docs/data_contract.md.

* `AdmittanceController` (full-time admittance, Ma et al. 2024-like): the robot
  only follows the human's force. Set-point = x + (D / K + dt / 2) xdot + f / k_adm,
  with f the measured force in the base frame and D, K the impedance controller's
  damping and stiffness. The velocity lead cancels the controller's own damping
  (-D xdot, which would otherwise oppose every motion the human leads) on
  average over the 100 ms the set-point is held, so the robot's force is about
  (K / k_adm) f, along the push.
* `RoleSwitchingController` (Franceschi et al. 2023-like, without intent
  prediction): the robot leads along its own straight path to the task's target
  (which it knows; the obstacle it does not), becomes a follower (the admittance
  above) while |f| exceeds a threshold, and leads again, re-planned from the
  current pose, once |f| has stayed below it for a hold time.

Both hold the orientation and the gripper they find at the episode's first step.
"""

from __future__ import annotations

import numpy as np

from lerobot_env_ur5hrc.controller import ImpedanceGains
from lerobot_env_ur5hrc.kinematics import tool_matrix

from lerobot_policy_idagc.acting import DEADBAND_N, FORCE_SAMPLES

STEP_DT = 0.1  # s, one policy step (10 Hz)
# How the force is read, shared with the policy's compliance switch so the two differ only in the set-point
# they start from: the newest 5 F/T samples (50 ms, the 0.1 N sensor noise to ~0.05 N), a 0.5 N soft deadband.
FORCE_WINDOW, FORCE_DEADBAND = FORCE_SAMPLES, DEADBAND_N
# Admittance stiffness (N/m): 1 cm of set-point offset per 3 N, so the robot adds about K / k_adm = 5x the
# human's push. Picked on seeds 100000-100003 of every profile (200, 300, 400 N/m gave mean theta 69-90 deg);
# softer makes the oscillatory human's tremor drag it along (negative W), stiffer makes the arm heavier.
ADMITTANCE_STIFFNESS = 300.0
_GAINS = ImpedanceGains()
# s: velocity lead of the set-point. D / K cancels the controller's damping force; half a step more
# because the arm moves on while the 10 Hz set-point is held, which would otherwise brake it again.
VELOCITY_LEAD = _GAINS.damping / _GAINS.stiffness + STEP_DT / 2
SWITCH_FORCE = 10.0  # N: above it the role-switching robot becomes the follower (a quarter of a nominal f_max)
SWITCH_HOLD_TIME = 0.5  # s the force must stay below SWITCH_FORCE before the robot leads again
LEADER_SPEED = 0.15  # m/s along the robot's own path: the nominal human's mean speed


def measured_force(obs: dict, window: int = FORCE_WINDOW) -> np.ndarray:
    """The human's push on the EE in the base frame (N): mean of the newest F/T samples, rotated out of
    the sensor frame with the EE orientation from the state (the sensor frame is the tool frame)."""
    force, state = obs.get("force"), obs.get("agent_pos")
    if force is None or state is None:
        raise ValueError(f"the pHRI baselines need the 'force' and 'agent_pos' observations, got keys {sorted(obs)}")
    force, state = np.asarray(force, dtype=np.float64), np.asarray(state, dtype=np.float64)
    if force.ndim != 2 or force.shape[1] != 6 or state.shape != (13,):
        raise ValueError(f"expected force (T, 6) and agent_pos (13,), got {force.shape} and {state.shape}")
    f_sensor = force[-window:, :3].mean(axis=0)
    return tool_matrix(state[10:13]) @ f_sensor


def _deadband(force: np.ndarray, width: float) -> np.ndarray:
    norm = float(np.linalg.norm(force))
    return force * max(0.0, 1.0 - width / norm) if norm > 0 else force


class AdmittanceController:
    """Full-time admittance: set-point = x + (D/K + dt/2) xdot + deadband(f) / k_adm, orientation and gripper held."""

    def __init__(self, stiffness: float = ADMITTANCE_STIFFNESS, deadband: float = FORCE_DEADBAND):
        if stiffness <= 0:
            raise ValueError(f"admittance stiffness must be > 0 N/m, got {stiffness}")
        self.stiffness, self.deadband = stiffness, deadband
        self._hold: np.ndarray | None = None  # [rx, ry, rz, gripper] kept all episode

    def reset(self, env=None) -> None:
        self._hold = None

    def _held(self, state: np.ndarray) -> np.ndarray:
        if self._hold is None:
            self._hold = np.array([*state[10:13], round(float(state[6]))])
        return self._hold

    def follow(self, obs: dict) -> np.ndarray:
        """The admittance set-point position for this observation."""
        state = np.asarray(obs["agent_pos"], dtype=np.float64)
        velocity = np.asarray(obs["motion"], dtype=np.float64)[-1, 3:]
        return state[7:10] + VELOCITY_LEAD * velocity + _deadband(measured_force(obs), self.deadband) / self.stiffness

    def action(self, state: np.ndarray, position: np.ndarray) -> np.ndarray:
        return np.concatenate([position, self._held(np.asarray(state, dtype=np.float64))]).astype(np.float32)

    def __call__(self, obs: dict) -> np.ndarray:
        return self.action(obs["agent_pos"], self.follow(obs))


class RoleSwitchingController:
    """Leader on a straight constant-speed path to the target, follower (admittance) while |f| > threshold.

    `role` is "leader" or "follower" after each call; `reset(env)` reads the target position from
    the env's task (`env.unwrapped.task_rules.target`), or pass `target=` to the constructor.
    """

    def __init__(self, target: np.ndarray | None = None, switch_force: float = SWITCH_FORCE,
                 hold_time: float = SWITCH_HOLD_TIME, speed: float = LEADER_SPEED,
                 admittance: AdmittanceController | None = None):
        if switch_force <= 0 or hold_time < 0 or speed <= 0:
            raise ValueError(f"need switch_force > 0, hold_time >= 0, speed > 0; "
                             f"got {switch_force}, {hold_time}, {speed}")
        self.switch_force, self.speed = switch_force, speed
        self.hold_steps = int(round(hold_time / STEP_DT))
        self.follower = admittance or AdmittanceController()
        self.target = None if target is None else self._checked_target(target)
        self.reset()

    @staticmethod
    def _checked_target(target) -> np.ndarray:
        target = np.asarray(target, dtype=np.float64)
        if target.shape != (3,) or not np.all(np.isfinite(target)):
            raise ValueError(f"role switching needs a finite (3,) target position, got {target!r}")
        return target

    def reset(self, env=None) -> None:
        if env is not None:
            target = getattr(env.unwrapped.task_rules, "target", None)
            if not isinstance(target, np.ndarray):
                raise ValueError(f"task {env.unwrapped.task_name!r} has no target position for the leader role "
                                 f"(task_rules.target is {type(target).__name__})")
            self.target = self._checked_target(target)
        self.follower.reset()
        self.role = "leader"
        self._quiet_steps = 0
        self._path_start: np.ndarray | None = None  # where the current leader path was planned from
        self._path_steps = 0

    def _plan(self, position: np.ndarray) -> None:
        self._path_start, self._path_steps = position.copy(), 0

    def _leader_point(self) -> np.ndarray:
        """The set-point on the straight path from the last re-plan pose to the target, at `speed`."""
        self._path_steps += 1
        delta = self.target - self._path_start
        length = float(np.linalg.norm(delta))
        travelled = min(self.speed * STEP_DT * self._path_steps, length)
        return self.target.copy() if length < 1e-9 else self._path_start + delta * (travelled / length)

    def __call__(self, obs: dict) -> np.ndarray:
        if self.target is None:
            raise ValueError("RoleSwitchingController has no target: pass target= or call reset(env) first")
        state = np.asarray(obs["agent_pos"], dtype=np.float64)
        pushed = np.linalg.norm(measured_force(obs)) > self.switch_force
        if pushed:
            self.role, self._quiet_steps = "follower", 0
        elif self.role == "follower":
            self._quiet_steps += 1
            if self._quiet_steps >= self.hold_steps:
                self.role = "leader"
                self._plan(state[7:10])
        if self.role == "follower":
            return self.follower(obs)
        if self._path_start is None:
            self._plan(state[7:10])
        return self.follower.action(state, self._leader_point())
