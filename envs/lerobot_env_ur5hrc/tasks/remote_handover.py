"""RemoteHandover: remote cooperation, "hand me the <colour> <shape>".

The human's hand enters and points at the named object (hovers above it) until
the robot holds it, then goes to a random handover place and waits. Some humans
(always a conflicting one) change the handover place half way there: an intent
change. Success: the named object held within 5 cm of the waiting hand.
"""

import numpy as np

from ..human import HumanProfile, ScriptedHuman
from ..sim import UR5Sim
from .base import HAND_REST, MODE_REMOTE, Task

NEW_PLACE_PROBABILITY = 0.25  # on top of the profile's disagreement
REACHED_RADIUS = 0.04  # TCP to object centre: close enough to close the gripper on it


def random_handover_place(rng: np.random.Generator) -> np.ndarray:
    return np.array([rng.uniform(0.55, 0.68), rng.uniform(-0.22, 0.22), rng.uniform(0.22, 0.36)])


def random_start_tcp(rng: np.random.Generator) -> np.ndarray:
    return np.array([rng.uniform(0.35, 0.42), rng.uniform(-0.1, 0.1), rng.uniform(0.28, 0.33)])


class RemoteHandover(Task):
    name = "RemoteHandover"
    max_episode_steps = 250
    stages = ("at the named object", "holding it", "handed over")

    def reset(self, sim: UR5Sim, rng: np.random.Generator, profile: HumanProfile) -> None:
        hand_start = HAND_REST + np.array([0.0, rng.uniform(-0.2, 0.2), 0.0])
        human = ScriptedHuman(profile, rng, hand_start)
        self.start_arm(sim, rng, random_start_tcp(rng), human)
        objects = self.layout_objects(sim, rng)
        self.target = objects[rng.integers(len(objects))]
        sim.settle()
        self.handover_place = random_handover_place(rng)
        self.point_at(sim, self.target, then=self.handover_place)
        self.new_place = self.redirect_at = None
        if rng.random() < NEW_PLACE_PROBABILITY + (1 - NEW_PLACE_PROBABILITY) * profile.disagreement:
            place = random_handover_place(rng)
            while np.linalg.norm(place - self.handover_place) < 0.12:
                place = random_handover_place(rng)
            self.new_place = place
        self.mode = MODE_REMOTE
        self.instruction = f"hand me the {self.target.description}"

    def update(self, sim: UR5Sim) -> None:
        if self.update_pointing(sim, self.target) and self.new_place is not None:
            segment = self.human.last_segment()
            self.redirect_at = segment.start_time + 0.5 * segment.duration
        elif self.redirect_at is not None and sim.data.time >= self.redirect_at:
            self.human.redirect(sim.data.time, [self.new_place])
            self.handover_place = self.new_place
            self.new_place = self.redirect_at = None

    def scene_goal(self, sim: UR5Sim) -> np.ndarray | None:
        # The named object until the robot holds it; then the hand is the goal (its track is an input).
        return None if sim.held_object == self.target.name else sim.object_pos(self.target.name)

    def is_success(self, sim: UR5Sim) -> bool:
        return self.handed_over(sim, self.target)

    def stages_done(self, sim: UR5Sim) -> int:
        if sim.held_object == self.target.name:
            return 2
        return int(np.linalg.norm(sim.ee_pos - sim.object_pos(self.target.name)) < REACHED_RADIUS)
