"""WritingAssist: the paper's writing task (its Figs. 7-8): all three modes and a spoken instruction.

1. autonomous: the robot pulls the marker out of its holder;
2. remote cooperation: once the marker is out, the human reaches out over the writing sheet and waits;
   the robot brings the marker (its EE handle) to the hand;
3. physical interaction: the human takes hold of the EE and writes one capital (`letters.py`) with the
   marker's tip in a plane just over the sheet, lifting the pen between strokes; some humans (always a
   conflicting one) first head for another spot on the sheet and change their mind; then it lets go;
4. autonomous: a moment later the human says to put the marker back: the instruction, and with it the
   env's `task` text, changes at that step. The robot stands the marker back in the holder's slot.

Success: the letter traced (over the pen-down part of the writing, the pen tip's mean distance from the
stroke path at most 1 cm, and no point of the path farther than COVERAGE_GAP from the tip's trace) and
the marker released, standing in its slot. The writing phase's pHRI figures and tracking error are in
`writing_metrics` and, from the step the human lets go, in `info["writing"]`.
"""

from collections.abc import Iterable

import numpy as np

from ..human import HumanProfile, ScriptedHuman
from ..kinematics import tool_matrix
from ..letters import check_letters, lay_out, letter_width
from ..metrics import phri_summary, stroke_coverage_gap, stroke_tracking_error
from ..sim import CONTROL_DT, MARKER, MARKER_HALF_LENGTH, UR5Sim
from .base import HAND_REST, MODE_AUTONOMOUS, MODE_PHYSICAL, MODE_REMOTE, Task
from .remote_handover import random_start_tcp

INSTRUCTION = "bring me the marker and help me write"
RETURN_INSTRUCTIONS = ("put the marker back", "put the marker back in its holder", "thanks, now put the marker back")

SHEET_TOP = 0.001  # m, the sheet's surface (MJCF writing_sheet)
WRITING_HEIGHT = SHEET_TOP + 0.003  # the tip's plane: just over the sheet (the marker has no contacts while held)
PEN_LIFT = 0.015  # m, the tip's height over the writing plane between strokes
LETTER_HEIGHT = (0.045, 0.06)  # m, cap height range
WRITING_SPEED_SCALE = 0.5  # writing is slower than the profile's reaching speed
# The page as the human sees it: it faces the robot (-x), so its right is +y and up the page is -x.
PAGE_RIGHT = np.array([0.0, 1.0, 0.0])
PAGE_UP = np.array([-1.0, 0.0, 0.0])

TRACKING_TOLERANCE = 0.01  # m, mean tip distance from the stroke path
COVERAGE_GAP = 0.015  # m, the farthest a point of the path may lie from the tip's trace
MARKER_OUT_HEIGHT = 0.05  # m, tip height at which the marker is out of the holder (its walls are 3 cm)
HANDOFF_RADIUS = 0.04  # m, EE handle to the waiting hand
HANDOFF_STEPS = 3  # env steps the handle must stay at the hand before the human takes it
WRONG_START_PROBABILITY = 0.25  # on top of the profile's disagreement
# |y| of the slot: where the objects of the other tasks lie, away from the front view's border (where a 64 px
# image leaves a few pixels of the marker), and clear of the sheet on the other side.
SLOT_OFFSET = (0.13, 0.19)
SLOT_RADIUS = 0.01  # m, tip to slot centre (xy) for the marker to be in its slot
UPRIGHT_COS = np.cos(np.radians(10.0))  # the standing marker's axis within 10 deg of vertical
AT_REST_SPEED = 0.02  # m/s


class WritingAssist(Task):
    name = "WritingAssist"
    max_episode_steps = 320
    stages = ("holding the marker", "handed to the human", "letter written", "marker back in its slot")

    def __init__(self, letters: str | Iterable[str] | None = None):
        """`letters`: the capitals an episode draws from (a string or iterable of them); None: every letter
        but `letters.HELD_OUT_LETTER`."""
        super().__init__()
        self.letters = check_letters(letters)
        self.writing_metrics = self._no_metrics()

    # ---------------------------------------------------------------- episode start
    def reset(self, sim: UR5Sim, rng: np.random.Generator, profile: HumanProfile) -> None:
        human = ScriptedHuman(profile, rng, HAND_REST + np.array([0.0, rng.uniform(-0.2, 0.2), 0.0]))
        self.start_arm(sim, rng, random_start_tcp(rng), human)
        side = rng.choice([-1.0, 1.0])
        self.slot = np.array([rng.uniform(0.40, 0.48), side * rng.uniform(*SLOT_OFFSET), 0.0])
        self.sheet = np.array([rng.uniform(0.56, 0.62), -side * rng.uniform(0.0, 0.08), 0.0])
        sim.place_mocap("marker_holder", self.slot)
        sim.place_mocap("writing_sheet", self.sheet)
        sim.place_body(MARKER, self.slot + np.array([0.0, 0.0, MARKER_HALF_LENGTH + 0.0005]))
        for i, name in enumerate(sim.object_names):  # not used here: parked behind the front camera
            sim.place_body(name, np.array([3.0, 0.3 * (i - 1), 0.0355]))
        sim.settle()

        self.letter = str(rng.choice(self.letters))
        height = rng.uniform(*LETTER_HEIGHT)
        centre = self.sheet + np.array([rng.uniform(-0.02, 0.02), rng.uniform(-0.03, 0.03), 0.0])
        origin = centre - 0.5 * height * (letter_width(self.letter) * PAGE_RIGHT + PAGE_UP)
        origin[2] = WRITING_HEIGHT
        self.strokes = lay_out(self.letter, origin, PAGE_RIGHT, PAGE_UP, height)
        # Where the hand waits for the marker: over the sheet, the marker's tip well above it.
        self.meeting_place = self.sheet + np.array([rng.uniform(-0.02, 0.04), rng.uniform(-0.05, 0.05),
                                                    rng.uniform(0.24, 0.30)])
        self.reach_delay = rng.uniform(0.0, 0.8)  # s after the marker is out until the hand moves
        self.return_instruction = str(rng.choice(RETURN_INSTRUCTIONS))
        self.wrong_start = None
        if rng.random() < WRONG_START_PROBABILITY + (1 - WRONG_START_PROBABILITY) * profile.disagreement:
            angle = rng.uniform(0.0, 2 * np.pi)
            self.wrong_start = self.strokes[0][0] + 0.05 * np.array([np.cos(angle), np.sin(angle), 0.0])
        self.instruction_delay = profile.reaction_delay + rng.uniform(0.3, 0.8)

        self.phase, self.mode, self.instruction = "fetch", MODE_AUTONOMOUS, INSTRUCTION
        self.reach_at = self.redirect_at = self.instruction_at = None
        self.steps_at_hand = 0
        self.tip_to_handle = np.zeros(3)
        self.pen_down: list[tuple[float, float]] = []  # the human's stroke intervals (s)
        self._trace: list[np.ndarray] = []  # per writing step: (10, 13) ticks of time, f_h, f_r, x, tip
        self.letter_traced = False
        self.writing_metrics = self._no_metrics()

    # ---------------------------------------------------------------- phases
    def update(self, sim: UR5Sim) -> None:
        t, human = sim.data.time, self.human
        if self.phase == "fetch":
            if self.reach_at is None and sim.held_object == MARKER and sim.marker_tip()[2] > MARKER_OUT_HEIGHT:
                self.reach_at = t + self.reach_delay
            if self.reach_at is not None and t >= self.reach_at:
                human.move_to(self.meeting_place)
                self.phase, self.mode = "bring", MODE_REMOTE
        elif self.phase == "bring":
            at_hand = (sim.held_object == MARKER and human.finished(t)
                       and np.linalg.norm(sim.handle_pos - human.hand_pos) < HANDOFF_RADIUS)
            self.steps_at_hand = self.steps_at_hand + 1 if at_hand else 0
            if self.steps_at_hand >= HANDOFF_STEPS:
                human.grab(t, sim.handle_pos)
                # The human aims the tip as if the tool stood upright: its tilt wobbles, the grasp is fixed.
                in_tool = sim.ee_mat.T @ (sim.handle_pos - sim.marker_tip())
                self.tip_to_handle = tool_matrix(np.zeros(3)) @ in_tool
                first = self.wrong_start if self.wrong_start is not None else self.strokes[0][0]
                human.move_to(self._handle_over(first))
                if self.wrong_start is not None:
                    segment = human.last_segment()
                    self.redirect_at = segment.start_time + 0.45 * segment.duration
                else:
                    self._plan_strokes()
                self.phase, self.mode = "write", MODE_PHYSICAL
        elif self.phase == "write":
            self._record_ticks(sim)
            if self.redirect_at is not None and t >= self.redirect_at:
                human.redirect(t, [self._handle_over(self.strokes[0][0])])
                self._plan_strokes()
                self.redirect_at = None
            elif (self.redirect_at is None and human.finished(t)
                  and np.linalg.norm(sim.handle_pos - human.goal) < 0.03):
                human.release(t)
                human.move_to(HAND_REST)
                self._score_writing()
                self.instruction_at = t + self.instruction_delay
                self.phase, self.mode = "wait", MODE_AUTONOMOUS
        elif self.phase == "wait" and t >= self.instruction_at:
            self.instruction = self.return_instruction  # the human says it: the env's task text changes
            self.phase = "return"

    def _handle_at(self, tip: np.ndarray) -> np.ndarray:
        """Where the human puts the handle to have the marker's tip at `tip`."""
        return tip + self.tip_to_handle

    def _handle_over(self, tip: np.ndarray) -> np.ndarray:
        return self._handle_at(tip + np.array([0.0, 0.0, PEN_LIFT]))

    def _plan_strokes(self) -> None:
        """Append the letter to the human's plan (it is above the first stroke's start by then): per stroke
        pen down, along its edges, pen up, over to the next one."""
        human, speed = self.human, WRITING_SPEED_SCALE
        for i, stroke in enumerate(self.strokes):
            if i:
                human.move_to(self._handle_over(stroke[0]), speed, pause=False)
            human.move_to(self._handle_at(stroke[0]), speed)  # hesitant humans pause before a stroke
            edges = []
            for point in stroke[1:]:
                human.move_to(self._handle_at(point), speed, pause=False)
                edges.append(human.last_segment())
            self.pen_down.append((edges[0].start_time, edges[-1].end_time))
            human.move_to(self._handle_over(stroke[-1]), speed, pause=False)

    def _record_ticks(self, sim: UR5Sim) -> None:
        trace = sim.tick_trace
        times = sim.data.time - CONTROL_DT * np.arange(len(trace) - 1, -1, -1)
        # The marker is welded to the tool: within 10 ms its tip keeps its offset from the TCP.
        tip = trace[:, 6:9] + (sim.marker_tip() - sim.ee_pos)
        self._trace.append(np.column_stack([times, trace, tip]))

    def _score_writing(self) -> None:
        ticks = np.concatenate(self._trace) if self._trace else np.zeros((0, 13))
        times, f_h, f_r, x, tip = ticks[:, 0], ticks[:, 1:4], ticks[:, 4:7], ticks[:, 7:10], ticks[:, 10:13]
        down = np.zeros(len(times), dtype=bool)
        for start, end in self.pen_down:
            down |= (times >= start) & (times <= end)
        tracking = stroke_tracking_error(tip[down], self.strokes)
        gap = stroke_coverage_gap(tip[down], self.strokes)
        self.letter_traced = bool(tracking <= TRACKING_TOLERANCE and gap <= COVERAGE_GAP)
        self.writing_metrics = {
            **phri_summary(f_h, f_r, x, dt=CONTROL_DT),
            "tracking_error_m": tracking,
            "coverage_gap_m": gap,
            "writing_s": float(len(times) * CONTROL_DT),
        }

    @staticmethod
    def _no_metrics() -> dict:
        keys = ("theta_deg", "i_asst_n", "mu", "w_j", "w_pos_j", "valid_samples", "interaction_s",
                "tracking_error_m", "coverage_gap_m", "writing_s")
        return dict.fromkeys(keys, float("nan"))

    # ---------------------------------------------------------------- outcome
    def extra_info(self, sim: UR5Sim) -> dict:
        # Only once written: an undefined figure (NaN) would make two identical episodes' infos differ.
        if self.phase in ("fetch", "bring", "write"):
            return {}
        return {"writing": {key: float(value) for key, value in self.writing_metrics.items()}}

    def scene_goal(self, sim: UR5Sim) -> np.ndarray | None:
        # The marker in its holder until it is held; the slot once the human asks for it back. In between
        # the human's hand leads.
        if self.phase == "fetch" and sim.held_object != MARKER:
            return sim.object_pos(MARKER)
        return self.slot if self.phase == "return" else None

    def marker_in_slot(self, sim: UR5Sim) -> bool:
        """Released, standing upright on the table in the slot, at rest."""
        if sim.held_object is not None:
            return False
        tip, dof = sim.marker_tip(), sim.object_dof[MARKER]
        return bool(
            np.linalg.norm(tip[:2] - self.slot[:2]) < SLOT_RADIUS
            and tip[2] < 0.003
            and sim.marker_axis()[2] > UPRIGHT_COS
            and np.linalg.norm(sim.data.qvel[dof : dof + 3]) < AT_REST_SPEED
        )

    def is_success(self, sim: UR5Sim) -> bool:
        return self.phase == "return" and self.letter_traced and self.marker_in_slot(sim)

    def stages_done(self, sim: UR5Sim) -> int:
        if self.phase in ("fetch", "bring"):
            return int(sim.held_object == MARKER)
        if self.phase == "write":
            return 2
        return 3 if self.letter_traced else 2
