"""Scripted experts that solve every task from privileged simulator state.

    expert = make_expert(env); obs, _ = env.reset(seed=0); expert.reset()
    action = expert(obs)

They read the simulator (object poses, the slot, the hand) and, in physical
interaction, the human's latent intent p*(t + lookahead): the expert follows what
the human wants, which is what an intent-estimating policy has to infer from the
force and motion histories.

Where the human points at the object to fetch (`task.pointing`), the expert reaches
under the pointing hand until the hand has arrived above the object, and only then
turns to the object's grasp yaw: its choices follow what the robot observes (the
hand track, then the object below the wrist camera), not privileged knowledge of
the layout, so a policy can imitate them (the imitation gap of a privileged expert).
"""

import numpy as np

from .sim import MARKER, MARKER_HALF_LENGTH, SHAPE_HALF_HEIGHT
from .tasks.base import MODE_PHYSICAL, OBJECT_AREA

LOOKAHEAD = 0.15  # s ahead on the human's latent trajectory
MAX_STEP = 0.03  # m per 10 Hz step: about 0.35 m/s through the impedance controller
APPROACH_HEIGHT = 0.12
LIFT_HEIGHT = 0.22
POINTED_RADIUS = 0.03  # m: the hand is above the pointed spot (xy) once this close to it


def _toward(current: np.ndarray, goal: np.ndarray, max_step: float = MAX_STEP) -> np.ndarray:
    delta = goal - current
    dist = np.linalg.norm(delta)
    return goal.copy() if dist <= max_step else current + delta * (max_step / dist)


def _yaw(quat: np.ndarray, shape: str) -> float:
    """Grasp yaw: the object's yaw, folded to (-pi/4, pi/4] for the square shapes."""
    if shape == "cylinder":
        return 0.0
    w, x, y, z = quat
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return float((yaw + np.pi / 4) % (np.pi / 2) - np.pi / 4)


class _Expert:
    def __init__(self, env):
        self.env = env.unwrapped
        self.sim = self.env.sim
        self.reset()

    @property
    def task(self):
        return self.env.task_rules

    def reset(self) -> None:
        self.phase = "start"
        self.counter = 0
        self.yaw = 0.0
        self.pointed = False  # the pointing hand has arrived above the object

    @property
    def approaching(self) -> bool:
        """Heading for the point above an object it will grasp (or a slot it will place in): a perturbed
        set-point here only delays the descent, which starts once the TCP is within 1 cm of that point, so
        the grasp itself stays exact."""
        return self.phase == "approach"

    def _action(self, pos: np.ndarray, gripper: float, yaw: float = 0.0) -> np.ndarray:
        return np.array([*pos, 0.0, 0.0, yaw, gripper], dtype=np.float32)

    def _follow_human(self) -> np.ndarray:
        """TCP set-point on the human's latent handle trajectory."""
        p, _ = self.task.human.latent(self.sim.data.time + LOOKAHEAD)
        return p - (self.sim.handle_pos - self.sim.ee_pos)

    def _grasp(self, obj) -> np.ndarray | None:
        """Pick `obj` up; returns the action, or None once it is held and lifted."""
        sim = self.sim
        tcp, pos = sim.ee_pos, sim.object_pos(obj.name)
        if self.phase == "start":
            self.phase = "approach"
        if self.phase == "approach":
            goal = pos + np.array([0.0, 0.0, APPROACH_HEIGHT])
            if not self._pointed_at(pos):
                goal[:2] = self._under_hand()
                return self._action(_toward(tcp, goal), 0.0, self.yaw)
            if np.linalg.norm(goal - tcp) < 0.01:
                self.yaw = _yaw(sim.data.xquat[sim.object_bodies[obj.name]], obj.shape)
                self.phase = "descend"
            return self._action(_toward(tcp, goal), 0.0, self.yaw)
        if self.phase == "descend":
            goal = pos + np.array([0.0, 0.0, 0.003])
            if np.linalg.norm(goal - tcp) < 0.006 and np.linalg.norm(sim.ee_vel) < 0.02:
                self.phase, self.counter = "close", 0
            return self._action(_toward(tcp, goal, 0.02), 0.0, self.yaw)
        if self.phase == "close":
            self.counter += 1
            if sim.held_object == obj.name:
                self.phase = "lift"
            elif self.counter > 10:  # missed: open and try again
                self.phase = "start"
            return self._action(tcp, 1.0, self.yaw)
        if self.phase == "lift":
            if tcp[2] > LIFT_HEIGHT - 0.02:
                self.phase = "carry"
                return None
            return self._action(_toward(tcp, np.array([tcp[0], tcp[1], LIFT_HEIGHT])), 1.0, self.yaw)
        return None

    def _pointed_at(self, pos: np.ndarray) -> bool:
        """Whether the human has pointed at the object (always, in tasks without a pointing gesture)."""
        if self.task.pointing is None:
            return True
        hand = self.task.human.hand_pos
        self.pointed = self.pointed or np.linalg.norm(hand[:2] - pos[:2]) < POINTED_RADIUS
        return self.pointed

    def _under_hand(self) -> np.ndarray:
        """The hand's xy, kept inside the area objects lie in."""
        low, high = OBJECT_AREA
        return np.clip(self.task.human.hand_pos[:2], low, high)

    def _bring_to_hand(self, obj) -> np.ndarray:
        sim = self.sim
        goal = self.task.human.hand_pos - (sim.object_pos(obj.name) - sim.ee_pos)
        return self._action(_toward(sim.ee_pos, goal), 1.0, self.yaw)


class PHRIObstacleExpert(_Expert):
    """Go with the human's latent path while coupled, then finish to the goal."""

    @property
    def approaching(self) -> bool:
        """Heading for the goal after the human let go: a perturbed set-point only delays the arrival, and
        the goal's 3 cm radius needs no exact final step."""
        return self.task.released

    def __call__(self, obs) -> np.ndarray:
        if self.task.mode == MODE_PHYSICAL:
            return self._action(self._follow_human(), 0.0)
        return self._action(_toward(self.sim.ee_pos, self.task.target), 0.0)


class RemoteHandoverExpert(_Expert):
    def __call__(self, obs) -> np.ndarray:
        obj = self.task.target
        action = self._grasp(obj)
        return action if action is not None else self._bring_to_hand(obj)


class GuidedPlaceExpert(_Expert):
    def __call__(self, obs) -> np.ndarray:
        task, sim, obj = self.task, self.sim, self.task.target
        if task.phase == "bring":
            action = self._grasp(obj)
            return action if action is not None else self._bring_to_hand(obj)
        if task.phase == "guide":
            return self._action(self._follow_human(), 1.0, self.yaw)
        # Placing: lower the object onto the slot, open, back off.
        slot = task.slots[task.right_slot]
        if self.phase != "release" and sim.held_object == obj.name:
            hold_offset = sim.object_pos(obj.name) - sim.ee_pos
            goal = slot + np.array([0.0, 0.0, SHAPE_HALF_HEIGHT[obj.shape] + 0.004]) - hold_offset
            if np.linalg.norm(goal - sim.ee_pos) < 0.006:
                self.phase = "release"
            return self._action(_toward(sim.ee_pos, goal, 0.02), 1.0, self.yaw)
        self.phase = "release"
        return self._action(_toward(sim.ee_pos, slot + np.array([0.0, 0.0, 0.2]), 0.01), 0.0, self.yaw)


class WritingAssistExpert(_Expert):
    """Pull the marker out and hold it up; bring the handle to the reaching hand; go with the writing hand;
    hold still once it lets go; when asked, stand the marker back in its slot."""

    GRASP_BELOW_TOP = 0.02  # m, TCP below the marker's top: the fingers close on its upper end
    MARKER_OUT_TCP_HEIGHT = 0.26  # m, where the marker is held up, out of the holder, waiting for the hand
    PLACE_CLEARANCE = 0.003  # m, the marker's end above the table it aims for
    RELEASE_HEIGHT = 0.008  # m: open once the end is this low (joint friction leaves the arm a few mm short)

    def reset(self) -> None:
        super().reset()
        self.hold: np.ndarray | None = None

    def __call__(self, obs) -> np.ndarray:
        task, sim = self.task, self.sim
        if task.phase == "fetch":
            return self._fetch_marker()
        if task.phase == "bring":
            return self._action(_toward(sim.ee_pos, task.human.hand_pos - (sim.handle_pos - sim.ee_pos)), 1.0)
        if task.phase == "write":
            return self._action(self._follow_human(), 1.0)
        if task.phase == "wait":  # nothing asked yet: stay where the human left the arm
            if self.hold is None:
                self.hold = sim.ee_pos.copy()
            return self._action(self.hold, 1.0)
        return self._put_back()

    def _fetch_marker(self) -> np.ndarray:
        sim = self.sim
        tcp, marker = sim.ee_pos, sim.object_pos(MARKER)
        grasp = marker + np.array([0.0, 0.0, MARKER_HALF_LENGTH - self.GRASP_BELOW_TOP])
        if self.phase == "start":
            self.phase = "approach"
        if self.phase == "approach":
            above = grasp + np.array([0.0, 0.0, 0.08])
            if np.linalg.norm(above - tcp) < 0.01:
                self.phase = "descend"
            return self._action(_toward(tcp, above), 0.0)
        if self.phase == "descend":
            if np.linalg.norm(grasp - tcp) < 0.004 and np.linalg.norm(sim.ee_vel) < 0.02:
                self.phase, self.counter = "close", 0
            return self._action(_toward(tcp, grasp, 0.02), 0.0)
        if self.phase == "close":
            self.counter += 1
            if sim.held_object == MARKER:
                self.phase = "lift"
            elif self.counter > 10:  # missed: open and try again
                self.phase = "start"
            return self._action(tcp, 1.0)
        # Lifted straight up, out of the holder, then held there until the hand reaches out.
        return self._action(_toward(tcp, np.array([tcp[0], tcp[1], self.MARKER_OUT_TCP_HEIGHT])), 1.0)

    def _put_back(self) -> np.ndarray:
        task, sim = self.task, self.sim
        if self.phase != "release" and sim.held_object == MARKER:
            hold_offset = sim.marker_tip() - sim.ee_pos
            down = task.slot + np.array([0.0, 0.0, self.PLACE_CLEARANCE]) - hold_offset
            above = down + np.array([0.0, 0.0, 0.06])
            if self.phase != "lower":
                # "approach", as on the way to a grasp: the recorder perturbs it, and the lowering starts
                # only once the TCP is within 1 cm of the point above the slot, so the placing stays exact.
                self.phase = "lower" if np.linalg.norm(above - sim.ee_pos) < 0.01 else "approach"
                return self._action(_toward(sim.ee_pos, above), 1.0)
            tip = sim.marker_tip()
            if (tip[2] < self.RELEASE_HEIGHT and np.linalg.norm(tip[:2] - task.slot[:2]) < 0.004
                    and np.linalg.norm(sim.ee_vel) < 0.02):
                self.phase = "release"
            return self._action(_toward(sim.ee_pos, down, 0.015), 1.0)
        # Open, wait for the fingers to clear the marker, then back off upwards.
        if self.phase != "release":
            self.phase, self.counter = "release", 0
        self.counter += 1
        if self.counter <= 3:
            return self._action(sim.ee_pos, 0.0)
        return self._action(_toward(sim.ee_pos, sim.ee_pos + np.array([0.0, 0.0, 0.1]), 0.01), 0.0)


EXPERTS = {"PHRIObstacle": PHRIObstacleExpert, "RemoteHandover": RemoteHandoverExpert, "GuidedPlace": GuidedPlaceExpert,
           "WritingAssist": WritingAssistExpert}


def make_expert(env) -> _Expert:
    name = env.unwrapped.task_name
    if name not in EXPERTS:
        raise ValueError(f"no expert for task {name!r}; experts exist for: {sorted(EXPERTS)}")
    return EXPERTS[name](env)
