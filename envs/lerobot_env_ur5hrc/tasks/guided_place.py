"""GuidedPlace: the paper's long-horizon placing task (Sec. V-C).

1. remote cooperation: the human points at the named object until the robot holds
   it; bring it to the waiting hand;
2. physical interaction: the human takes the EE handle and guides the arm to the
   right one of two slots, which lie outside both cameras' view until the arm is
   above them (some humans, always a conflicting one, head for the wrong slot
   first and change their mind half way);
3. autonomous: the human lets go above the slot; the robot lowers and places.
Success: the object released, resting inside the right slot.
"""

import numpy as np

from ..human import HumanProfile, ScriptedHuman
from ..sim import UR5Sim
from .base import HAND_REST, HANDLE_ABOVE_TCP, MODE_AUTONOMOUS, MODE_PHYSICAL, MODE_REMOTE, Task
from .remote_handover import random_handover_place, random_start_tcp

SLOT_Y = 0.52  # |y| of the slots: outside the front camera's frustum
SLOT_RADIUS = 0.035
CARRY_HEIGHT = 0.16  # TCP height when guided above a slot
WRONG_SLOT_PROBABILITY = 0.25  # on top of the profile's disagreement
HANDOFF_STEPS = 3  # env steps the object must stay at the hand before the human takes over


class GuidedPlace(Task):
    name = "GuidedPlace"
    max_episode_steps = 400
    stages = ("holding the named object", "handed to the human", "guided above the right slot", "placed")

    def reset(self, sim: UR5Sim, rng: np.random.Generator, profile: HumanProfile) -> None:
        human = ScriptedHuman(profile, rng, HAND_REST + np.array([0.0, rng.uniform(-0.2, 0.2), 0.0]))
        self.start_arm(sim, rng, random_start_tcp(rng), human)
        self.slots = [np.array([rng.uniform(0.30, 0.42), side * SLOT_Y, 0.0]) for side in (1.0, -1.0)]
        for i, slot in enumerate(self.slots):
            sim.place_mocap(f"slot_{i}", slot + np.array([0.0, 0.0, 0.002]))
        self.right_slot = int(rng.integers(2))
        objects = self.layout_objects(sim, rng)
        self.target = objects[rng.integers(len(objects))]
        sim.settle()
        self.point_at(sim, self.target, then=random_handover_place(rng))
        self.wrong_first = rng.random() < WRONG_SLOT_PROBABILITY + (1 - WRONG_SLOT_PROBABILITY) * profile.disagreement
        self.redirect_at = None
        self.steps_at_hand = 0
        self.phase = "bring"
        self.mode = MODE_REMOTE
        self.instruction = f"hand me the {self.target.description}, then place it where I guide you"

    def above_slot(self, index: int) -> np.ndarray:
        """Where the human guides the handle: above the slot."""
        return self.slots[index] + np.array([0.0, 0.0, CARRY_HEIGHT + HANDLE_ABOVE_TCP])

    def update(self, sim: UR5Sim) -> None:
        t, human = sim.data.time, self.human
        if self.phase == "bring":
            self.update_pointing(sim, self.target)
            self.steps_at_hand = self.steps_at_hand + 1 if self.handed_over(sim, self.target) else 0
            if self.steps_at_hand >= HANDOFF_STEPS:
                human.grab(t, sim.handle_pos)
                first = 1 - self.right_slot if self.wrong_first else self.right_slot
                human.move_to(self.above_slot(first))
                if self.wrong_first:
                    segment = human.last_segment()
                    self.redirect_at = segment.start_time + 0.45 * segment.duration
                self.phase, self.mode = "guide", MODE_PHYSICAL
        elif self.phase == "guide":
            if self.redirect_at is not None and t >= self.redirect_at:
                human.redirect(t, [self.above_slot(self.right_slot)])
                self.redirect_at = None
            elif self.redirect_at is None and human.finished(t) and np.linalg.norm(sim.handle_pos - human.goal) < 0.03:
                human.release(t)
                human.move_to(HAND_REST)
                self.phase, self.mode = "place", MODE_AUTONOMOUS

    def scene_goal(self, sim: UR5Sim) -> np.ndarray | None:
        # The named object until it is held; the right slot once the human lets go above it (the wrist
        # camera sees it then). In between the human's hand leads.
        if self.phase == "bring" and sim.held_object != self.target.name:
            return sim.object_pos(self.target.name)
        return self.slots[self.right_slot] if self.phase == "place" else None

    def is_success(self, sim: UR5Sim) -> bool:
        if self.phase != "place" or sim.held_object is not None:
            return False
        pos = sim.object_pos(self.target.name)
        slot = self.slots[self.right_slot]
        return np.linalg.norm(pos[:2] - slot[:2]) < SLOT_RADIUS and pos[2] < self.target.half_height + 0.01

    def stages_done(self, sim: UR5Sim) -> int:
        if self.phase != "bring":
            return 2 if self.phase == "guide" else 3
        return int(sim.held_object == self.target.name)
