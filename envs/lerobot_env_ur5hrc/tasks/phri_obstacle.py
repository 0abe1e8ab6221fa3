"""PHRIObstacle: physical guidance around an obstacle the robot cannot see (paper Sec. V-A).

Robot and human hold the EE together and move along a straight shared path from
A to B. On the path stands an obstacle that the cameras do not render: a low
wide one (the human guides the arm over it) or a high pillar (around it, on the
robot's side, so the arm never straddles it). The human notices it at a
profile-dependent distance, redirects the latent goal through two via points,
then lets go; the robot must finish to B alone. B is marked in the scene (a
magenta ball on a post, well inside the front camera's view): without it the
robot cannot know where to stop once the human's hand is gone.
Success: TCP within 3 cm of B after the release, and no contact with the obstacle
(contact ends the episode).
"""

import numpy as np

from ..human import HumanProfile, ScriptedHuman
from ..sim import UR5Sim
from .base import HAND_REST, HANDLE_ABOVE_TCP, MODE_AUTONOMOUS, MODE_PHYSICAL, Task

GRIPPER_HALF_LENGTH = 0.055  # gripper extent along the path (tool y)
GRIPPER_HALF_WIDTH = 0.03  # across the path (tool x)
CLEARANCE = 0.035
SUCCESS_RADIUS = 0.03
# |y| of A and B (the path runs across the table, in front of the robot base). B stays well inside the
# front camera's view, away from its border, so that finishing to the magenta marker after the release is
# a matter of seeing it, not of a marker cut off at the image edge. A moves out by about as much, so the
# path keeps its length: on a shorter one the human would notice the obstacle before moving in most
# episodes, and a conflicting human would never get to correct itself before the detour.
START_OFFSET = (0.42, 0.48)  # inside the reachable annulus (env.REACH)
GOAL_OFFSET = (0.15, 0.19)
# Where the obstacle's centre lies along A->B: a little past the midpoint, leaving the human an approach
# before it (at least its notice distance, in most episodes) and the robot a stretch of its own to B.
OBSTACLE_AT = (0.44, 0.60)
PILLAR_TOP = (0.27, 0.30)  # m: well above the path (the human guides around it, not over), below the forearm


class PHRIObstacle(Task):
    name = "PHRIObstacle"
    max_episode_steps = 200
    stages = ("past the obstacle", "guided to the goal", "at the goal")

    def reset(self, sim: UR5Sim, rng: np.random.Generator, profile: HumanProfile) -> None:
        x, z = rng.uniform(0.45, 0.55), rng.uniform(0.14, 0.18)
        sign = rng.choice([-1.0, 1.0])
        self.start = np.array([x, -sign * rng.uniform(*START_OFFSET), z])
        self.target = np.array([x, sign * rng.uniform(*GOAL_OFFSET), z])
        self.direction = (self.target - self.start) / np.linalg.norm(self.target - self.start)
        self.kind = str(rng.choice(["low", "high"]))
        used = f"obstacle_{self.kind}"  # the other one stays parked off the table
        # The box's half sizes (x across the path, y along it, z) from the scene itself, so the human's
        # detour always clears the box the physics collides with.
        half = sim.model.geom_size[sim.model.geom(used).id].copy()
        centre = self.start + rng.uniform(*OBSTACLE_AT) * (self.target - self.start)
        centre[0] += rng.uniform(-0.02, 0.02)
        self.obstacle_centre = centre

        entry = centre - self.direction * (half[1] + GRIPPER_HALF_LENGTH + CLEARANCE)
        exit_ = centre + self.direction * (half[1] + GRIPPER_HALF_LENGTH + CLEARANCE)
        if self.kind == "low":
            top = z + rng.uniform(-0.005, 0.04)
            obstacle_pos = np.array([centre[0], centre[1], top - half[2]])
            lift = np.array([0.0, 0.0, top - z + 0.06])
            self.via = [entry + lift, exit_ + lift]
        else:
            # Its top stays below the forearm, which reaches over it while the TCP is at the path's +y end
            # (the arm's links lie on the TCP's -y side, where the pillar stands then).
            top = rng.uniform(*PILLAR_TOP)
            obstacle_pos = np.array([centre[0], centre[1], top - half[2]])
            side = np.array([-(half[0] + GRIPPER_HALF_WIDTH + 0.06), 0.0, 0.0])
            self.via = [entry + side, exit_ + side]

        offset = np.array([0.0, 0.0, HANDLE_ABOVE_TCP])
        human = ScriptedHuman(profile, rng, self.start + offset)
        self.start_arm(sim, rng, self.start, human)
        sim.place_mocap(used, obstacle_pos)
        sim.place_goal_marker(self.target)  # B is marked in the scene: the robot finishes to it alone
        self.layout_objects(sim, rng)  # decoration: they sit below the path
        sim.settle()
        human.grab(sim.data.time, sim.handle_pos)
        # A conflicting human first heads for a target of its own, then agrees on B.
        self.disagree_until = None
        if rng.random() < profile.disagreement:
            human.move_to(self.target + offset + np.array([rng.choice([-0.08, 0.08]), 0.0, 0.0]))
            self.disagree_until = rng.uniform(0.8, 1.4)
        else:
            human.move_to(self.target + offset)
        # The human notices the obstacle early enough to react (its delay at peak speed) and still turn.
        peak_speed = 1.875 * profile.speed
        self.notice_distance = half[1] + GRIPPER_HALF_LENGTH + CLEARANCE + 0.06 + profile.reaction_delay * peak_speed
        self.noticed = False
        self.released = False
        self.mode = MODE_PHYSICAL
        self.instruction = "move with me to the magenta goal and follow my guidance around what you cannot see"

    def update(self, sim: UR5Sim) -> None:
        t, human = sim.data.time, self.human
        offset = np.array([0.0, 0.0, HANDLE_ABOVE_TCP])
        if self.disagree_until is not None and t >= self.disagree_until:
            human.redirect(t, [self.target + offset])
            self.disagree_until = None
        along = (self.obstacle_centre - sim.ee_pos) @ self.direction
        if not self.noticed and along < self.notice_distance:
            human.redirect(t, [p + offset for p in self.via])
            self.noticed = True
            self.disagree_until = None
        if self.noticed and not self.released and human.finished(t):
            if np.linalg.norm(sim.handle_pos - human.goal) < 0.03:
                human.release(t)
                human.move_to(HAND_REST)
                self.released = True
                self.mode = MODE_AUTONOMOUS

    def scene_goal(self, sim: UR5Sim) -> np.ndarray:
        return self.target  # B, marked in the scene from the start

    def is_success(self, sim: UR5Sim) -> bool:
        return self.released and not sim.contact_obstacle and np.linalg.norm(sim.ee_pos - self.target) < SUCCESS_RADIUS

    def is_failure(self, sim: UR5Sim) -> bool:
        return sim.contact_obstacle

    def stages_done(self, sim: UR5Sim) -> int:
        if self.released:
            return 2
        return int((sim.ee_pos - self.obstacle_centre) @ self.direction > 0 and not sim.contact_obstacle)
