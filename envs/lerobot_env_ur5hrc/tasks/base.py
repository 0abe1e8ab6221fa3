"""What every task shares: the interaction modes, the object layout, the start pose."""

from dataclasses import dataclass

import numpy as np

from ..human import HumanProfile, ScriptedHuman
from ..sim import N_OBJECTS, SHAPE_HALF_HEIGHT, SHAPES, UR5Sim

MODE_AUTONOMOUS, MODE_REMOTE, MODE_PHYSICAL = 0, 1, 2

COLOURS = {
    "red": (0.85, 0.15, 0.12, 1.0),
    "green": (0.15, 0.65, 0.2, 1.0),
    "blue": (0.15, 0.3, 0.85, 1.0),
    "yellow": (0.95, 0.85, 0.1, 1.0),
    "white": (0.95, 0.95, 0.95, 1.0),
    "black": (0.05, 0.05, 0.05, 1.0),
}

# Arm configuration family (elbow up, wrist down) that seeds every IK solve.
Q_SEED = np.array([np.pi, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0.0])
# Where the human's hand rests when it is not involved (out of the way, on the human's side).
HAND_REST = np.array([0.95, 0.0, 0.35])
# Where objects lie: (x, y) low and high corners in the base frame.
OBJECT_AREA = ((0.40, -0.17), (0.62, 0.17))
# How high above the object the human's hand hovers when pointing at it.
POINT_HEIGHT = 0.16
# Handle-to-TCP offset with the tool pointing down: the hand holds the gripper body above the fingers.
HANDLE_ABOVE_TCP = 0.08


@dataclass
class SceneObject:
    name: str  # simulator body
    colour: str
    shape: str
    yaw: float

    @property
    def description(self) -> str:
        return f"{self.colour} {self.shape}"

    @property
    def half_height(self) -> float:
        return SHAPE_HALF_HEIGHT[self.shape]


class Task:
    """A task's rules. The env calls `reset` once per episode and `update` once per env step."""

    name: str
    max_episode_steps: int
    # Milestones in order, the last one success: the env's reward is the fraction reached so far.
    stages: tuple[str, ...]

    def __init__(self):
        self.mode = MODE_AUTONOMOUS
        self.instruction = ""
        self.human: ScriptedHuman | None = None
        # Where the human's hand points (hovers) to name the object to fetch; None: no pointing gesture.
        self.pointing: np.ndarray | None = None
        self._after_pointing: np.ndarray | None = None  # where the hand goes once the robot holds the object

    def reset(self, sim: UR5Sim, rng: np.random.Generator, profile: HumanProfile) -> None:
        raise NotImplementedError

    def update(self, sim: UR5Sim) -> None:
        """Phase logic at 10 Hz (after the env step's 10 controller ticks)."""
        raise NotImplementedError

    def is_success(self, sim: UR5Sim) -> bool:
        raise NotImplementedError

    def is_failure(self, sim: UR5Sim) -> bool:
        return False

    def stages_done(self, sim: UR5Sim) -> int:
        """How many of `stages` before success hold now (the env keeps the episode's best)."""
        raise NotImplementedError

    def extra_info(self, sim: UR5Sim) -> dict:
        """Task-specific entries of the env's `info` (e.g. figures of a finished phase)."""
        return {}

    def scene_goal(self, sim: UR5Sim) -> np.ndarray | None:
        """Where the current phase takes the TCP, when the cameras show it (a training label, never an
        observation); None when the goal is not in view or the human's hand is the goal."""
        return None

    # ---- shared helpers ----
    def start_arm(self, sim: UR5Sim, rng: np.random.Generator, tcp: np.ndarray, human: ScriptedHuman) -> None:
        q = sim.solve_ik(tcp, np.zeros(3), Q_SEED)
        sim.reset(q, rng, human)
        self.human = human

    def point_at(self, sim: UR5Sim, obj: "SceneObject", then: np.ndarray) -> None:
        """The human's hand moves above the object and points ("this one") until the robot holds it, then
        goes to `then` (`update_pointing`)."""
        self.pointing = sim.object_pos(obj.name) + np.array([0.0, 0.0, POINT_HEIGHT])
        self.human.move_to(self.pointing)
        self._after_pointing = np.asarray(then, dtype=float)

    def update_pointing(self, sim: UR5Sim, obj: "SceneObject") -> bool:
        """Call every step while pointing: True at the step the robot holds `obj` and the hand leaves."""
        if self._after_pointing is None or sim.held_object != obj.name:
            return False
        self.human.move_to(self._after_pointing)
        self._after_pointing = None
        return True

    def handed_over(self, sim: UR5Sim, obj: "SceneObject") -> bool:
        """The object held at the hand, which has stopped pointing and arrived where it waits (not while
        it leaves the object it pointed at, right above the lifted object)."""
        return self._after_pointing is None and self.human.finished(sim.data.time) and self.object_at_hand(sim, obj)

    def layout_objects(self, sim: UR5Sim, rng: np.random.Generator) -> list[SceneObject]:
        """Three distinct (colour, shape) objects at non-overlapping spots in front of the robot."""
        combos = [(c, s) for c in COLOURS for s in SHAPES]
        picks = rng.choice(len(combos), size=N_OBJECTS, replace=False)
        spots = _spread_points(rng, N_OBJECTS, low=OBJECT_AREA[0], high=OBJECT_AREA[1], min_gap=0.10)
        objects = []
        for name, pick, (x, y) in zip(sim.object_names, picks, spots, strict=True):
            colour, shape = combos[pick]
            yaw = 0.0 if shape == "cylinder" else float(rng.uniform(-0.4, 0.4))
            obj = SceneObject(name, colour, shape, yaw)
            sim.place_object(name, shape, COLOURS[colour], np.array([x, y, obj.half_height + 0.0005]), yaw)
            objects.append(obj)
        return objects

    def object_at_hand(self, sim: UR5Sim, obj: SceneObject, radius: float = 0.05) -> bool:
        return sim.held_object == obj.name and np.linalg.norm(sim.object_pos(obj.name) - self.human.hand_pos) < radius


def _spread_points(rng, n, low, high, min_gap, tries=1000):
    points: list[np.ndarray] = []
    for _ in range(tries):
        p = rng.uniform(low, high)
        if all(np.linalg.norm(p - q) >= min_gap for q in points):
            points.append(p)
            if len(points) == n:
                return points
    raise RuntimeError(f"could not place {n} objects {min_gap} m apart in {low}..{high}")
