"""The physical simulation: MuJoCo model, the 100 Hz control tick, gripper and grasp, sensing.

One controller tick (10 ms) = control from the last sensed state, 5 physics steps
of 2 ms, then sensing at the new time (`mj_step1` leaves kinematics, Jacobians
and contacts fresh for the next tick, so nothing is computed twice).

Grasping simplification: a parallel gripper closes on the object by friction
contacts, but the hold itself is a weld equality (`grasp`) switched on when the
gripper is commanded closed and both fingers touch the same object, and off when
the gripper opens. The weld carries the payload, so its weight reaches the F/T
sensor as on the real arm; while welded the object has no contacts of its own.
"""

from importlib import resources

import mujoco
import numpy as np

from .controller import CartesianImpedanceController, ImpedanceGains
from .ft_sensor import FTSensor
from .history import HistoryWindow
from .human import ScriptedHuman
from .kinematics import cross3, tool_matrix, tool_rotvec

PHYSICS_DT = 0.002
CONTROL_DT = 0.01
PHYSICS_STEPS_PER_TICK = 5
TICKS_PER_STEP = 10  # controller ticks per 10 Hz policy (env) step
FINGER_TRAVEL = 0.04  # m per finger
ARM_DOF = 6
FT_BATCH_TICKS = 10  # F/T batch size: one env step
N_OBJECTS = 3
SHAPES = ("cube", "cylinder", "block")
SHAPE_HALF_HEIGHT = {"cube": 0.02, "cylinder": 0.025, "block": 0.035}
HIDDEN_GROUP = 4  # geom group the renderer never shows (inactive object shapes)
OBSTACLE_GROUP = 3  # geom group of the obstacles: physical, hidden from the cameras
MARKER = "marker"  # WritingAssist's marker body: graspable like the objects, never laid out with them
MARKER_HALF_LENGTH = 0.06  # m, matches the marker geom in the MJCF


def load_model() -> mujoco.MjModel:
    path = resources.files("lerobot_env_ur5hrc") / "assets" / "ur5hrc.xml"
    return mujoco.MjModel.from_xml_path(str(path))


class UR5Sim:
    def __init__(self, obs_window: int, ft_noise_std: tuple[float, float] = (0.1, 0.005),
                 gains: ImpedanceGains = ImpedanceGains()):
        self.model = load_model()
        self.data = mujoco.MjData(self.model)
        m = self.model
        assert abs(m.opt.timestep - PHYSICS_DT) < 1e-12
        self.tcp_id = m.site("tcp").id
        self.handle_id = m.site("handle").id
        self.tool_body = m.body("tool").id
        self.hand_mocap = m.body_mocapid[m.body("hand").id]
        self.finger_geoms = (m.geom("finger_left").id, m.geom("finger_right").id)
        self.finger_qpos = (m.joint("finger_left").qposadr[0], m.joint("finger_right").qposadr[0])
        self.grasp_eq = m.equality("grasp").id
        self.object_names = [f"obj_{i}" for i in range(N_OBJECTS)]
        graspable = [*self.object_names, MARKER]
        self.object_bodies = {n: m.body(n).id for n in graspable}
        self.shape_geoms = {n: {s: m.geom(f"{n}_{s}").id for s in SHAPES} for n in self.object_names}
        self._geom_to_object = {g: n for n, geoms in self.shape_geoms.items() for g in geoms.values()}
        self._geom_to_object[m.geom(MARKER).id] = MARKER
        self.object_qpos = {n: m.jnt_qposadr[m.body_jntadr[b]] for n, b in self.object_bodies.items()}
        self.object_dof = {n: m.jnt_dofadr[m.body_jntadr[b]] for n, b in self.object_bodies.items()}
        self._active_geom = {n: self.shape_geoms[n][SHAPES[0]] for n in self.object_names}
        self._active_geom[MARKER] = m.geom(MARKER).id
        self._obstacle_sensors = [m.sensor_adr[m.sensor(f"hit_obstacle_{kind}").id] for kind in ("low", "high")]
        self.controller = CartesianImpedanceController(gains, m.actuator_ctrlrange[:ARM_DOF, 1].copy())
        self.ft = FTSensor(m, self.data, ft_noise_std, max_ticks=FT_BATCH_TICKS)

        self.force_history = HistoryWindow(obs_window, 6)
        self.motion_history = HistoryWindow(obs_window, 6)
        self.human_history = HistoryWindow(obs_window, 6)

        self.jac = np.zeros((6, m.nv))  # TCP [Jp; Jr]
        self.jacp, self.jacr = self.jac[:3], self.jac[3:]
        self.ee_pos = np.zeros(3)
        self.ee_mat = np.eye(3)
        self.twist = np.zeros(6)  # TCP [v, w]
        self.ee_vel, self.ee_angvel = self.twist[:3], self.twist[3:]
        self.handle_pos = np.zeros(3)
        self.handle_vel = np.zeros(3)
        self.target_pos = np.zeros(3)
        self.target_quat = np.array([1.0, 0.0, 0.0, 0.0])
        self.gripper_command = 0.0
        self.held_object: str | None = None
        self.contact_obstacle = False
        self.human: ScriptedHuman | None = None
        self._motion_row = np.zeros(6)
        self._human_row = np.zeros(6)
        # Per controller tick of the last `run_ticks`: f_h, f_r (base frame, the tick's applied forces) and
        # the TCP position after the tick, so pHRI metrics can be computed at 100 Hz. NaN rows after a reset:
        # one policy step's shape always, so vector envs can stack the infos of an env that just reset.
        self.tick_trace = np.full((TICKS_PER_STEP, 9), np.nan)
        self._rng = np.random.default_rng(0)
        # Views into MjData, made once: attribute access on MjData builds a new array every time.
        d = self.data
        self._qvel_arm = d.qvel[:ARM_DOF]
        self._bias_arm = d.qfrc_bias[:ARM_DOF]
        self._ctrl_arm = d.ctrl[:ARM_DOF]
        self._ctrl_fingers = d.ctrl[ARM_DOF : ARM_DOF + 2]
        self._xfrc_tool = d.xfrc_applied[self.tool_body]
        self._tool_com = d.xipos[self.tool_body]
        self._hand_mocap_pos = d.mocap_pos[self.hand_mocap]
        self._tcp_pos = d.site_xpos[self.tcp_id]
        self._tcp_mat = d.site_xmat[self.tcp_id]
        self._handle_site_pos = d.site_xpos[self.handle_id]
        self._jac_arm = self.jac[:, :ARM_DOF]
        self._sensordata = d.sensordata

    # ---------------------------------------------------------------- reset
    def reset(self, q_arm: np.ndarray, rng: np.random.Generator, human: ScriptedHuman) -> None:
        """Arm at rest in q_arm, gripper open, nothing held; objects must be placed before `settle`."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        d.qpos[:ARM_DOF] = q_arm
        d.eq_active[self.grasp_eq] = 0
        # An episode that ended holding an object left its collisions off; placing a shape object sets them
        # anew, placing the marker does not.
        self._release()
        self.gripper_command = 0.0
        self.contact_obstacle = False
        self.human = human
        self.tick_trace = np.full((TICKS_PER_STEP, 9), np.nan)
        self._rng = rng
        mujoco.mj_forward(m, d)
        self._sense()
        self.set_target(self.ee_pos.copy(), tool_rotvec(self.ee_mat), 0.0)

    def settle(self) -> None:
        """Call after placing objects: the controller takes hold, histories start from this state."""
        mujoco.mj_forward(self.model, self.data)
        self._sense()
        self._apply_control()
        mujoco.mj_forward(self.model, self.data)  # sensors see the held (not falling) arm
        self.contact_obstacle = False
        self._sense()
        self.ft.record(0)
        self.force_history.fill(self.ft.readings(1, self._rng.standard_normal((1, 6)))[0])
        self.motion_history.fill(self._motion_row)
        self.human_history.fill(self._human_row)

    def solve_ik(self, pos: np.ndarray, rotvec: np.ndarray, q_seed: np.ndarray, iters: int = 200) -> np.ndarray:
        """Damped least-squares IK of the TCP (reset only; uses a scratch MjData)."""
        m = self.model
        d = mujoco.MjData(m)
        d.qpos[:ARM_DOF] = q_seed
        target_mat = tool_matrix(rotvec)
        err, jac = np.zeros(6), np.zeros((6, m.nv))
        quat_t, quat_c, quat_e = np.zeros(4), np.zeros(4), np.zeros(4)
        mujoco.mju_mat2Quat(quat_t, target_mat.ravel())
        for _ in range(iters):
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            err[:3] = pos - d.site_xpos[self.tcp_id]
            mujoco.mju_mat2Quat(quat_c, d.site_xmat[self.tcp_id])
            mujoco.mju_negQuat(quat_c, quat_c)
            mujoco.mju_mulQuat(quat_e, quat_t, quat_c)
            mujoco.mju_quat2Vel(err[3:], quat_e, 1.0)
            if np.abs(err).max() < 1e-7:
                break
            mujoco.mj_jacSite(m, d, jac[:3], jac[3:], self.tcp_id)
            arm = jac[:, :ARM_DOF]
            d.qpos[:ARM_DOF] += arm.T @ np.linalg.solve(arm @ arm.T + 1e-6 * np.eye(6), err)
        if np.abs(err).max() > 1e-4:
            raise ValueError(f"IK did not converge for position {pos} rotvec {rotvec} (error {np.abs(err).max():.2e})")
        return d.qpos[:ARM_DOF].copy()

    # ---------------------------------------------------------------- commands
    def set_target(self, pos: np.ndarray, rotvec: np.ndarray, gripper: float) -> None:
        self.target_pos[:] = pos
        mujoco.mju_mat2Quat(self.target_quat, tool_matrix(rotvec).ravel())
        self.gripper_command = float(gripper)

    def place_object(self, name: str, shape: str, rgba: tuple, pos: np.ndarray, yaw: float = 0.0) -> None:
        """Give object `name` its shape (the other shape geoms go contact-free and hidden) and pose."""
        m = self.model
        for other, geom in self.shape_geoms[name].items():
            active = other == shape
            m.geom_contype[geom] = 1 if active else 0
            m.geom_conaffinity[geom] = 3 if active else 0
            m.geom_group[geom] = 0 if active else HIDDEN_GROUP
            if active:
                m.geom_rgba[geom] = rgba
                self._active_geom[name] = geom
        self.place_body(name, pos, yaw)

    def place_body(self, name: str, pos: np.ndarray, yaw: float = 0.0) -> None:
        """Put a free body (an object, the marker) upright at `pos`, turned by `yaw`, at rest."""
        adr, dof = self.object_qpos[name], self.object_dof[name]
        self.data.qpos[adr : adr + 3] = pos
        self.data.qpos[adr + 3 : adr + 7] = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
        self.data.qvel[dof : dof + 6] = 0.0

    def place_mocap(self, body: str, pos: np.ndarray) -> None:
        """Move a static scene body (obstacle, slot); call after `reset`, which restores the defaults."""
        self.data.mocap_pos[self.model.body_mocapid[self.model.body(body).id]] = pos

    def place_goal_marker(self, pos: np.ndarray) -> None:
        """The goal marker's ball at `pos`, its post reaching down to the table (the post is visual only)."""
        self.place_mocap("goal_marker", pos)
        post = self.model.geom("goal_post").id
        self.model.geom_size[post, 1] = pos[2] / 2
        self.model.geom_pos[post, 2] = -pos[2] / 2

    # ---------------------------------------------------------------- stepping
    def run_ticks(self, n_ticks: int) -> None:
        """Advance n_ticks controller ticks; F/T readings are computed per batch of up to 10 ticks."""
        done = 0
        trace = self.tick_trace = np.empty((n_ticks, 9))
        while done < n_ticks:
            batch = min(FT_BATCH_TICKS, n_ticks - done)
            for tick in range(batch):
                self._tick()
                self.ft.record(tick)
                row = trace[done + tick]
                row[:3] = self.human.force
                row[3:6] = self.controller.wrench[:3]
                row[6:] = self.ee_pos
            self.force_history.push_rows(self.ft.readings(batch, self._rng.standard_normal((batch, 6))))
            done += batch
        self._update_grasp()

    def _tick(self) -> None:
        m, d = self.model, self.data
        self._apply_control()
        mujoco.mj_step2(m, d)
        mujoco.mj_step(m, d, nstep=PHYSICS_STEPS_PER_TICK - 1)
        mujoco.mj_step1(m, d)
        self._sense()
        self.motion_history.push(self._motion_row)
        self.human_history.push(self._human_row)
        sensors = self._sensordata
        if sensors[self._obstacle_sensors[0]] or sensors[self._obstacle_sensors[1]]:
            self.contact_obstacle = True

    def _apply_control(self) -> None:
        """Human force, hand mocap and joint torques from the last sensed state (held for one tick)."""
        human = self.human
        f_h = human.tick(self.data.time, CONTROL_DT, self.handle_pos, self.handle_vel)
        if human.coupled:
            # xfrc_applied acts at the body COM: add the moment of f_h about it.
            self._xfrc_tool[:3] = f_h
            self._xfrc_tool[3:] = cross3(self.handle_pos - self._tool_com, f_h)
        else:
            self._xfrc_tool[:] = 0.0
        self._hand_mocap_pos[:] = human.hand_pos
        self._ctrl_arm[:] = self.controller.torques(
            self.ee_pos, self._tcp_mat, self.twist, self._jac_arm,
            self._qvel_arm, self._bias_arm, self.target_pos, self.target_quat,
        )
        self._ctrl_fingers[:] = FINGER_TRAVEL * (1.0 - self.gripper_command)

    def _sense(self) -> None:
        """Read the TCP, handle and hand state at the current time (kinematics are fresh)."""
        mujoco.mj_jacSite(self.model, self.data, self.jacp, self.jacr, self.tcp_id)
        np.matmul(self._jac_arm, self._qvel_arm, out=self.twist)
        self.ee_pos = self._tcp_pos.copy()
        self.ee_mat = self._tcp_mat.reshape(3, 3).copy()
        self.handle_pos = self._handle_site_pos.copy()
        self.handle_vel = self.ee_vel + cross3(self.ee_angvel, self.handle_pos - self.ee_pos)
        self._motion_row[:3] = self.ee_pos
        self._motion_row[3:] = self.ee_vel
        if self.human is not None:
            self._human_row[:3] = self.human.hand_pos
            self._human_row[3:] = self.human.hand_vel

    # ---------------------------------------------------------------- grasp
    def _touching_fingers(self) -> dict[str, int]:
        d = self.data
        touches: dict[str, int] = {}
        for geom_pair in d.contact.geom[: d.ncon]:
            a, b = int(geom_pair[0]), int(geom_pair[1])
            for finger, other in ((a, b), (b, a)):
                if finger in self.finger_geoms and other in self._geom_to_object:
                    name = self._geom_to_object[other]
                    touches[name] = touches.get(name, 0) | (1 << self.finger_geoms.index(finger))
        return touches

    def _update_grasp(self) -> None:
        if self.gripper_command < 0.5:
            self._release()
            return
        if self.held_object is not None:
            return
        for name, fingers in self._touching_fingers().items():
            if fingers == 0b11:
                self._weld(name)
                return

    def _release(self) -> None:
        """Let go of the held object, if any: the weld off, its collisions back on."""
        if self.held_object is not None:
            self._set_collisions(self.held_object, True)
            self.data.eq_active[self.grasp_eq] = 0
            self.held_object = None

    def _weld(self, name: str) -> None:
        """Attach `name` to the tool at its current relative pose."""
        m, d = self.model, self.data
        body = self.object_bodies[name]
        m.eq_obj2id[self.grasp_eq] = body
        tool_mat = d.xmat[self.tool_body].reshape(3, 3)
        rel_pos = tool_mat.T @ (d.xpos[body] - d.xpos[self.tool_body])
        tool_quat_conj = np.zeros(4)
        rel_quat = np.zeros(4)
        mujoco.mju_negQuat(tool_quat_conj, d.xquat[self.tool_body])
        mujoco.mju_mulQuat(rel_quat, tool_quat_conj, d.xquat[body])
        # weld data: anchor (3), relative pose of body2 in body1 (pos 3, quat 4), torque scale
        m.eq_data[self.grasp_eq, 0:3] = 0.0
        m.eq_data[self.grasp_eq, 3:6] = rel_pos
        m.eq_data[self.grasp_eq, 6:10] = rel_quat
        m.eq_data[self.grasp_eq, 10] = 1.0
        d.eq_active[self.grasp_eq] = 1
        # While welded the finger contacts only squeeze what the weld already holds: drop them
        # (a third of the physics time while carrying). The object collides again once released.
        self._set_collisions(name, False)
        self.held_object = name

    def _set_collisions(self, name: str, on: bool) -> None:
        geom = self._active_geom[name]
        self.model.geom_contype[geom] = 1 if on else 0
        self.model.geom_conaffinity[geom] = 3 if on else 0

    # ---------------------------------------------------------------- state
    @property
    def gripper_closure(self) -> float:
        """0 open .. 1 closed (clipped: soft joint limits let the fingers overshoot by a hair)."""
        q = self.data.qpos
        opening = (q[self.finger_qpos[0]] + q[self.finger_qpos[1]]) / (2 * FINGER_TRAVEL)
        return min(max(1.0 - opening, 0.0), 1.0)

    def agent_pos(self) -> np.ndarray:
        out = np.empty(13, dtype=np.float32)
        out[:6] = self.data.qpos[:ARM_DOF]
        out[6] = self.gripper_closure
        out[7:10] = self.ee_pos
        out[10:13] = tool_rotvec(self.ee_mat)
        return out

    def object_pos(self, name: str) -> np.ndarray:
        return self.data.xpos[self.object_bodies[name]].copy()

    def marker_axis(self) -> np.ndarray:
        """Unit vector from the marker's tip to its cap."""
        return self.data.xmat[self.object_bodies[MARKER]].reshape(3, 3)[:, 2].copy()

    def marker_tip(self) -> np.ndarray:
        """The marker's writing end."""
        return self.object_pos(MARKER) - MARKER_HALF_LENGTH * self.marker_axis()

    def robot_force(self) -> np.ndarray:
        """f_r: the controller's commanded force at the EE, base frame."""
        return self.controller.wrench[:3].copy()

