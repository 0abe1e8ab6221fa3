"""A scripted pick-and-place controller for LIBERO tasks whose goal is a list of `(In obj region)` /
`(On obj target)` predicates. It reads privileged simulator state (object geometry, finger positions) and
acts on LIBERO's OSC_POSE deltas, as a policy would: 7 numbers in [-1, 1] (x, y, z in units of 5 cm, rotation
axis-angle in units of 0.5 rad, gripper -1 open / +1 closed).

Per predicate: above the object (fingers turned across its narrowest horizontal side), descend, close, lift,
over the target, lower until the object's bottom is just above the target's top, open, rise. It only
solves some tasks: `screen` finds which (see cli.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

POS_UNIT = 0.05  # m per unit action (OSC_POSE output_max)
ROT_UNIT = 0.5  # rad per unit action
OPEN, CLOSED = -1.0, 1.0


@dataclass
class ControllerParams:
    hover: float = 0.10  # m above the object's top before descending
    grasp_depth: float = 0.035  # m below the object's top where the fingertips close (at most half its height)
    lift: float = 0.12  # m the object's bottom clears the target's top while carried
    release_gap: float = 0.015  # m between the object's bottom and the target's top at release
    pos_tolerance: float = 0.008  # m
    gain: float = 1.0
    max_speed: float = 0.6  # in action units (3 cm per step)
    close_steps: int = 12
    open_steps: int = 8
    empty_grip: float = 0.0025  # finger joint (m) below which the closed gripper holds nothing: grasp again
    phase_timeout: int = 60  # steps before a move that cannot reach its goal gives up and goes on
    align_yaw: bool = True
    max_grip_width: float = 0.07  # m: a wider object (a bowl) is grasped by its rim
    rim_inset: float = 0.012  # m from the rim's outer edge to the grasp point


def _yaw_rotation(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _axis_angle(rotation: np.ndarray) -> np.ndarray:
    """The rotation vector of a rotation matrix."""
    cos = np.clip((np.trace(rotation) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    if angle < 1e-6:
        return np.zeros(3)
    axis = np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0], rotation[1, 0] - rotation[0, 1]])
    norm = np.linalg.norm(axis)
    if norm < 1e-6:  # angle near pi
        w, v = np.linalg.eigh((rotation + rotation.T) / 2.0)
        return v[:, np.argmax(w)] * angle
    return axis / norm * angle


class SceneGeometry:
    """World-frame collision geometry of LIBERO objects, from the MuJoCo model (privileged)."""

    def __init__(self, problem):
        self.problem = problem
        self.sim = problem.sim
        model = self.sim.model
        self._model = model._model if hasattr(model, "_model") else model
        self._geoms: dict[str, np.ndarray] = {}

    def _body_ids(self, name: str) -> set[int]:
        root = self.problem.obj_body_id[name]
        parents = self._model.body_parentid
        ids = {root}
        for body in range(self._model.nbody):  # descendants: parents precede children in MuJoCo's order
            if parents[body] in ids:
                ids.add(body)
        return ids

    def geoms(self, name: str) -> np.ndarray:
        if name not in self._geoms:
            m = self._model
            bodies = self._body_ids(name)
            self._geoms[name] = np.array([g for g in range(m.ngeom) if m.geom_bodyid[g] in bodies
                                          and (m.geom_contype[g] or m.geom_conaffinity[g])], dtype=int)
        return self._geoms[name]

    def points(self, name: str) -> np.ndarray:
        """Corners of each collision geom's bounding box, in the world frame (N*8, 3)."""
        m, d = self._model, self.sim.data
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
        out = []
        for g in self.geoms(name):
            center, half = m.geom_aabb[g, :3], m.geom_aabb[g, 3:]
            local = center + corners * half
            out.append(d.geom_xpos[g] + local @ d.geom_xmat[g].reshape(3, 3).T)
        if not out:  # no collision geometry: the body origin
            return self.sim.data.body_xpos[self.problem.obj_body_id[name]][None].copy()
        return np.concatenate(out)

    def box(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        pts = self.points(name)
        return pts.min(0), pts.max(0)

    def narrow_axis(self, name: str) -> tuple[np.ndarray, float]:
        """The horizontal direction along which the object is narrowest, and its width there."""
        xy = self.points(name)[:, :2]
        best = (np.array([1.0, 0.0]), np.inf)
        for angle in np.linspace(0.0, np.pi, 36, endpoint=False):
            u = np.array([np.cos(angle), np.sin(angle)])
            proj = xy @ u
            width = proj.max() - proj.min()
            if width < best[1] - 1e-4:
                best = (u, width)
        return best


class PickPlaceController:
    """One episode's controller; `__call__()` returns the next action (reads the state itself)."""

    def __init__(self, problem, params: ControllerParams | None = None):
        self.problem = problem
        self.p = params or ControllerParams()
        self.geo = SceneGeometry(problem)
        self.goals = [tuple(g) for g in problem.parsed_problem["goal_state"]]
        for goal in self.goals:
            if goal[0].lower() not in ("in", "on") or len(goal) != 3 or goal[1] not in problem.objects_dict:
                raise NotImplementedError(f"the scripted controller handles (In|On movable target), not {goal}")
        self.robot = problem.robots[0]
        self._phase_queue: list = []
        self._home_rotation = None
        self._target_rotation = None
        self._counter = 0
        self._goal_index = 0
        self._gripper = OPEN
        self._grasp_offset = np.zeros(2)
        self._rim = False
        self.phase = "start"

    # --- state -------------------------------------------------------------------------------------------
    def _eef(self) -> np.ndarray:  # the grip site: the observation's robot0_eef_pos
        return np.array(self.problem.sim.data.site_xpos[self.robot.eef_site_id], dtype=float)

    def _eef_rotation(self) -> np.ndarray:  # the frame OSC_POSE rotates
        return np.array(self.problem.sim.data.site_xmat[self.robot.eef_site_id], dtype=float).reshape(3, 3)

    def _finger_axis(self) -> np.ndarray:
        d, model = self.problem.sim.data, self.problem.sim.model
        left = d.body_xpos[model.body_name2id(self.robot.gripper.naming_prefix + "leftfinger")]
        right = d.body_xpos[model.body_name2id(self.robot.gripper.naming_prefix + "rightfinger")]
        v = (left - right)[:2]
        return v / (np.linalg.norm(v) + 1e-9)

    def _finger_opening(self) -> float:
        qpos = self.problem.sim.data.qpos[self.robot._ref_gripper_joint_pos_indexes]
        return float(np.max(np.abs(qpos)))

    def _target_top(self, target: str) -> tuple[np.ndarray, float]:
        """xy where the object goes and the height of the target's top there."""
        problem = self.problem
        if target in problem.object_sites_dict:
            site_xy = problem.sim.data.get_site_xpos(target)[:2].copy()
            owner = target.rsplit("_", 2)[0] if target.endswith("_region") else None
            owner = next((name for name in problem.objects_dict if target.startswith(name + "_")), owner)
            if owner in problem.objects_dict:
                lo, hi = self.geo.box(owner)
                return site_xy, hi[2]
            return site_xy, problem.sim.data.get_site_xpos(target)[2]
        lo, hi = self.geo.box(target)
        xy = problem.sim.data.body_xpos[problem.obj_body_id[target]][:2].copy()
        return xy, hi[2]

    def done(self, goal) -> bool:
        return bool(self.problem._eval_predicate(list(goal)))

    # --- actions -----------------------------------------------------------------------------------------
    def _move(self, target: np.ndarray, speed: float | None = None) -> np.ndarray:
        delta = (target - self._eef()) * self.p.gain / POS_UNIT
        limit = self.p.max_speed if speed is None else speed
        norm = np.linalg.norm(delta)
        if norm > limit:
            delta = delta / norm * limit
        rot = _axis_angle(self._target_rotation @ self._eef_rotation().T) / ROT_UNIT
        rot = np.clip(rot, -0.5, 0.5)
        return np.concatenate([delta, rot, [self._gripper]])

    def _reached(self, target: np.ndarray, tol: float | None = None) -> bool:
        return np.linalg.norm(target - self._eef()) < (tol or self.p.pos_tolerance)

    def _plan_grasp(self, obj: str) -> None:
        """The fingers' direction and the grasp point's offset from the object's box centre: across the
        narrowest side, or for an object wider than the open gripper radially across its rim, on the side
        nearest the gripper."""
        axis, width = self.geo.narrow_axis(obj)
        self._grasp_offset = np.zeros(2)
        self._rim = width > self.p.max_grip_width
        if self._rim:
            lo, hi = self.geo.box(obj)
            center = (lo + hi)[:2] / 2
            toward = self._eef()[:2] - center
            axis = toward / (np.linalg.norm(toward) + 1e-9)
            xy = self.geo.points(obj)[:, :2] - center
            radius = (xy @ axis).max()
            self._grasp_offset = axis * (radius - self.p.rim_inset)
        if not self.p.align_yaw:
            self._target_rotation = self._home_rotation
            return
        finger = self._finger_axis()
        angle = np.arctan2(finger[0] * axis[1] - finger[1] * axis[0], finger @ axis)
        angle = (angle + np.pi / 2) % np.pi - np.pi / 2  # the fingers are symmetric: turn at most 90 degrees
        self._target_rotation = _yaw_rotation(angle) @ self._eef_rotation()

    def __call__(self) -> np.ndarray:
        if self._home_rotation is None:
            self._home_rotation = self._eef_rotation()
            self._target_rotation = self._home_rotation
        while self._goal_index < len(self.goals) and self.phase == "start" and self.done(self.goals[self._goal_index]):
            self._goal_index += 1
        if self._goal_index >= len(self.goals):
            self._gripper = OPEN
            return self._move(self._eef())
        _, obj, target = self.goals[self._goal_index]
        p = self.p
        lo, hi = self.geo.box(obj)
        center = (lo + hi) / 2
        eef = self._eef()

        if self.phase == "start":
            self._gripper = OPEN
            self._plan_grasp(obj)
            self.phase = "above"
        grasp_xy = center[:2] + self._grasp_offset
        if self.phase == "above":
            goal = np.array([grasp_xy[0], grasp_xy[1], hi[2] + p.hover])
            self._counter += 1
            if self._reached(goal, 0.02) or self._counter > p.phase_timeout:
                self.phase, self._counter = "descend", 0
            return self._move(goal)
        if self.phase == "descend":
            depth = min(p.grasp_depth, (hi[2] - lo[2]) / 2)
            goal = np.array([grasp_xy[0], grasp_xy[1], hi[2] - depth])
            if self._reached(goal) or self._counter > p.phase_timeout:
                self.phase, self._counter = "close", 0
            self._counter += 1
            return self._move(goal, speed=0.4)
        if self.phase == "close":
            self._gripper = CLOSED
            self._counter += 1
            if self._counter >= p.close_steps:
                self._counter = 0
                if self._finger_opening() < p.empty_grip:  # closed on nothing: back up and grasp again
                    self.phase = "regrasp"
                else:
                    self.phase = "lift"
                    self._carry_offset = eef[2] - lo[2]  # eef above the object's bottom while it hangs in the grasp
            return self._move(eef, speed=0.0)
        if self.phase == "regrasp":
            self._gripper = OPEN
            goal = np.array([eef[0], eef[1], hi[2] + p.hover])
            self._counter += 1
            if self._reached(goal, 0.02) or self._counter > 20:
                self.phase, self._counter = "start", 0
                self._target_rotation = self._home_rotation
            return self._move(goal)
        if self.phase in ("lift", "over", "lower") and self._finger_opening() < p.empty_grip:
            self.phase, self._counter = "regrasp", 0  # dropped it on the way
            return self._move(eef)
        target_xy, target_top = self._target_top(target)
        # The object's origin (what the In / On predicates test), not the gripper, goes over the target.
        target_xy = target_xy + eef[:2] - self.problem.sim.data.body_xpos[self.problem.obj_body_id[obj]][:2]
        carry_z = target_top + p.lift + self._carry_offset
        if self.phase == "lift":
            goal = np.array([eef[0], eef[1], carry_z])
            if eef[2] > carry_z - 0.02:
                self.phase = "over"
            return self._move(goal)
        if self.phase == "over":
            goal = np.array([target_xy[0], target_xy[1], carry_z])
            if self._reached(goal, 0.01):
                self.phase = "lower"
            return self._move(goal)
        if self.phase == "lower":
            release_z = target_top + p.release_gap + (eef[2] - lo[2])
            goal = np.array([target_xy[0], target_xy[1], release_z])
            self._counter += 1
            if self._reached(goal, 0.01) or self._counter > 60:
                self.phase, self._counter = "open", 0
            return self._move(goal, speed=0.3)
        if self.phase == "open":
            self._gripper = OPEN
            self._counter += 1
            if self._counter >= p.open_steps:
                self.phase, self._counter = "retreat", 0
            return self._move(eef, speed=0.0)
        if self.phase == "retreat":
            goal = np.array([eef[0], eef[1], target_top + p.hover + 0.05])
            self._counter += 1
            if self._counter > 15 or self._reached(goal, 0.02):
                self.phase, self._counter = "start", 0
                self._target_rotation = self._home_rotation
                if self.done(self.goals[self._goal_index]):
                    self._goal_index += 1
            return self._move(goal)
        raise RuntimeError(self.phase)
