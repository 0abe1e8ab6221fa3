"""The scripted human: latent minimum-jerk intent, hand motion, spring-damper coupling.

The human's intent is a latent trajectory p*(t) of the point it cares about (the
EE handle in physical interaction, its own hand in remote cooperation), built
from minimum-jerk segments (Flash & Hogan 1985). Tasks steer it with `move_to`
(append a segment) and `redirect` (drop the plan and head elsewhere after the
profile's reaction delay: an intent change; p* stops there and turns, so its
velocity restarts from zero).

* Physical interaction (`coupled`): the hand holds the handle, so the tracked hand
  is the handle, and the human pushes with f_h = K_h (p* - x) + D_h (v* - xdot),
  clipped to the profile's force limit (plus force noise). A robot that stiffly
  ignores f_h deviates from its own path by at most f_max / K_robot.
* Remote cooperation (not coupled): the hand itself follows p* (moves, points, waits).

Profiles change gains, speed, delays, noise and disagreement (see PROFILES).
"""

import math
from dataclasses import dataclass

import numpy as np

GRIP_SETTLE_TIME = 0.15  # s, time constant of the hand closing onto the handle after grabbing


@dataclass(frozen=True)
class HumanProfile:
    name: str
    stiffness: float  # N/m, hand-handle spring
    damping: float  # N s/m
    max_force: float  # N, the human's force limit
    speed: float  # m/s, average speed of a minimum-jerk segment
    reaction_delay: float  # s, from noticing to acting
    force_noise: float  # N, white noise on f_h
    tremor_amplitude: float  # m, sinusoidal tremor of p*
    tremor_frequency: float  # Hz
    dwell: float  # s, pause after each segment (hesitation)
    disagreement: float  # probability of first committing to a wrong intent, then correcting


PROFILES: dict[str, HumanProfile] = {
    p.name: p
    for p in (
        HumanProfile("nominal", 400.0, 40.0, 40.0, 0.15, 0.30, 0.5, 0.0, 0.0, 0.0, 0.0),
        HumanProfile("hesitant", 250.0, 35.0, 25.0, 0.09, 0.60, 0.5, 0.0, 0.0, 0.6, 0.0),
        HumanProfile("aggressive", 700.0, 50.0, 60.0, 0.24, 0.15, 1.0, 0.0, 0.0, 0.0, 0.0),
        HumanProfile("oscillatory", 400.0, 30.0, 40.0, 0.15, 0.30, 1.0, 0.012, 2.5, 0.0, 0.0),
        HumanProfile("conflicting", 450.0, 40.0, 45.0, 0.15, 0.30, 0.8, 0.0, 0.0, 0.0, 1.0),
    )
}


def get_profile(name: str) -> HumanProfile:
    if name not in PROFILES:
        raise ValueError(f"unknown human_profile {name!r}; valid profiles: {sorted(PROFILES)}")
    return PROFILES[name]


@dataclass
class MinJerkSegment:
    start_time: float
    duration: float
    start: np.ndarray
    end: np.ndarray

    def __post_init__(self):
        self._delta = self.end - self.start

    @property
    def end_time(self) -> float:
        return self.start_time + self.duration

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        tau = min(max((t - self.start_time) / self.duration, 0.0), 1.0)
        shape = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
        rate = 30.0 * tau**2 * (1.0 - tau) ** 2 / self.duration
        return self.start + shape * self._delta, rate * self._delta


class ScriptedHuman:
    def __init__(self, profile: HumanProfile, rng: np.random.Generator, start: np.ndarray, time: float = 0.0):
        self.profile = profile
        self.rng = rng
        self._segments: list[MinJerkSegment] = [MinJerkSegment(time, 1.0, start.copy(), start.copy())]
        self.goal = start.copy()
        self.coupled = False
        self.hand_pos = start.copy()
        self.hand_vel = np.zeros(3)
        self.force = np.zeros(3)
        self.intent_change_times: list[float] = []  # when each redirect takes effect in p*
        self.time = time  # last tick time, so new segments never start in the past
        self._grip_offset = np.zeros(3)  # hand-to-handle offset, fades out after grabbing
        self._noise = np.zeros((0, 3))  # force noise, drawn 10 ticks at a time
        self._noise_index = 0
        tremor_dir = rng.normal(size=3)
        self._tremor_dir = tremor_dir / np.linalg.norm(tremor_dir)
        self._tremor_phase = rng.uniform(0, 2 * np.pi)

    # ---- planning (called by tasks at 10 Hz) ----
    def _duration(self, start: np.ndarray, end: np.ndarray, speed_scale: float) -> float:
        return max(float(np.linalg.norm(end - start)) / (self.profile.speed * speed_scale), 0.4)

    def move_to(self, end: np.ndarray, speed_scale: float = 1.0, pause: bool = True) -> None:
        """Append a minimum-jerk segment (after the last one and, with `pause`, the profile's dwell: a
        writer hesitates before a stroke, not at each corner inside it)."""
        last = self._segments[-1]
        start_time = max(last.end_time + (self.profile.dwell if pause else 0.0), self.time)
        self._segments.append(
            MinJerkSegment(start_time, self._duration(last.end, end, speed_scale), last.end.copy(), end.copy())
        )
        self.goal = end.copy()

    def wait(self, duration: float) -> None:
        """Append a pause at the plan's last point."""
        last = self._segments[-1]
        start_time = max(last.end_time, self.time)
        self._segments.append(MinJerkSegment(start_time, duration, last.end.copy(), last.end.copy()))

    def redirect(self, t: float, waypoints: list[np.ndarray], speed_scale: float = 1.0) -> None:
        """Intent change: after the reaction delay, leave the current plan for `waypoints`."""
        start_time = t + self.profile.reaction_delay
        start, _ = self.latent(start_time)
        self._segments = [s for s in self._segments if s.start_time < start_time]
        self._segments.append(MinJerkSegment(start_time, 1e-3, start, start.copy()))
        for point in waypoints:
            self.move_to(point, speed_scale)
        self.intent_change_times.append(start_time)

    def last_segment(self) -> MinJerkSegment:
        """The last planned segment."""
        return self._segments[-1]

    def finished(self, t: float) -> bool:
        return t >= self._segments[-1].end_time

    def latent(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """p*(t), v*(t) of the current plan (without tremor)."""
        # Segments are chronological: the latest one that has started is in charge.
        for segment in reversed(self._segments):
            if t >= segment.start_time:
                return segment.sample(t)
        return self._segments[0].sample(t)

    def intended(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Where the hand means to be at `t` under the current plan: p*, v* plus the profile's tremor."""
        p, v = self.latent(t)
        prof = self.profile
        if prof.tremor_amplitude > 0:
            w = 2 * np.pi * prof.tremor_frequency
            phase = w * t + self._tremor_phase
            p = p + prof.tremor_amplitude * np.sin(phase) * self._tremor_dir
            v = v + prof.tremor_amplitude * w * np.cos(phase) * self._tremor_dir
        return p, v

    # ---- coupling (called by the simulator at 100 Hz) ----
    def grab(self, t: float, handle_pos: np.ndarray) -> None:
        """Take hold of the EE handle: the plan restarts from the handle, the hand closes in."""
        self.coupled = True
        self._grip_offset = self.hand_pos - handle_pos
        self._segments = [MinJerkSegment(t, 1e-3, handle_pos.copy(), handle_pos.copy())]
        self.goal = handle_pos.copy()

    def release(self, t: float) -> None:
        """Let go: the plan restarts from the current hand position."""
        self.coupled = False
        self.force[:] = 0.0
        self._segments = [MinJerkSegment(t, 1e-3, self.hand_pos.copy(), self.hand_pos.copy())]
        self.goal = self.hand_pos.copy()

    def tick(self, t: float, dt: float, handle_pos: np.ndarray, handle_vel: np.ndarray) -> np.ndarray:
        """Advance one controller tick; returns f_h (zero when not coupled)."""
        self.time = t
        p, v = self.intended(t)
        prof = self.profile
        if not self.coupled:
            self.hand_pos, self.hand_vel = p, v
            return self.force
        force = prof.stiffness * (p - handle_pos) + prof.damping * (v - handle_vel)
        norm = np.sqrt(force @ force)
        if norm > prof.max_force:
            force *= prof.max_force / norm
        if self._noise_index == len(self._noise):
            self._noise, self._noise_index = self.rng.standard_normal((10, 3)), 0
        self.force = force + prof.force_noise * self._noise[self._noise_index]
        self._noise_index += 1
        self._grip_offset *= math.exp(-dt / GRIP_SETTLE_TIME)
        self.hand_pos = handle_pos + self._grip_offset
        self.hand_vel = handle_vel.copy()
        return self.force
