"""The writing task, the paper's Figs. 7-8: success and writing-phase pHRI per method, and mode-switch latency.

Closed-loop WritingAssist-v0 episodes on held-out seeds (>= 100000) per human profile, for saved LeRobot
policies (IDAGC, ACT, BAKU: whatever `PolicyRunner` loads), the two pHRI controllers of Fig. 5 and the
privileged expert. The figures are phri_eval's, over its window (the ticks of the steps the task ran in
physical interaction: here from the handover to the human letting go of the marker):

* handed_over: the share of episodes that reached the writing phase (the human took the marker);
* theta, I_ASST, mu, W, W+ (phri_eval.DEFINITIONS), success (the task's `is_success`: letter traced and
  marker back in its slot), the stroke-tracking error (the task's `info["writing"]`, mm; only where the
  human finished the letter);
* for a policy with a mode head (IDAGC), the mode-switch latency: per switch of the task's true mode, the
  steps until the policy's predicted mode is the new one (`switch_latencies`).

The controllers only know physical interaction, so they run the writing phase only: the expert fetches
and brings the marker and puts it back (`WritingPhaseOnly`).

    result = run_writing_comparison({"IDAGC": ckpt}, seeds=range(100000, 100004), profiles=["nominal"])
    print(markdown_table(result["rows"], TABLE_COLUMNS))  # phri_eval's
"""

from __future__ import annotations

import numpy as np

from lerobot_env_ur5hrc.tasks.base import MODE_PHYSICAL
from lerobot_env_ur5hrc.tasks.writing_assist import COVERAGE_GAP, PEN_LIFT, TRACKING_TOLERANCE, WRITING_HEIGHT

from . import phri_controllers as baselines
from .phri_eval import (METRIC_KEYS, ExpertController, PolicyController, _check_inputs, _json_float,
                        episode_metrics, rollouts, summarize)

GYM_ID = "lerobot_env_ur5hrc/WritingAssist-v0"
PHRI_KEYS = ("theta_deg", "i_asst_n", "mu", "w_j", "w_pos_j")
WRITING_KEYS = (*METRIC_KEYS, "handed_over", "tracking_error_mm", "switch_latency_steps", "missed_switches")
TABLE_COLUMNS = ("method", "profile", "episodes", "success_rate", "handed_over", "theta_deg", "i_asst_n", "mu",
                 "w_j", "w_pos_j", "tracking_error_mm", "switch_latency_steps", "missed_switches")
CONTROLLER_NOTE = ('"expert (privileged)" drives the whole episode reading the human\'s hidden intent: the reference. '
                   "The two pHRI controllers only know physical interaction: the privileged expert fetches the "
                   "marker, brings it to the hand and puts it back, the controller acts from the handover (the "
                   "task's true switch to physical interaction) to the human's release; role switching leads "
                   "toward the sheet's centre with the pen lifted (it sees the sheet, not the letter).")
SCORES_NOTE = (f"success_rate: the task's is_success (the letter traced: the pen-down tip within "
               f"{TRACKING_TOLERANCE * 100:.0f} cm of the strokes on average, no point of them farther than "
               f"{COVERAGE_GAP * 100:.1f} cm from its trace; then the marker back in its slot); handed_over: the share "
               "of episodes that reached the writing phase (the pHRI figures average those); tracking_error_mm: the "
               "pen-down tip's mean distance from the strokes, where the human finished the letter.")
LATENCY_NOTE = ("Mode-switch latency: per switch of the task's true mode (autonomous -> remote -> physical -> "
                "autonomous), the steps (0.1 s) from the switch until the policy's mode head first predicts the "
                "new mode (0 when it already did), mean over the episode's switches; missed_switches counts those "
                "it never predicted before the next switch or the episode's end. Only for a policy with a mode head.")


def switch_latencies(true_modes, predicted_modes) -> list[int | None]:
    """Per switch of the true mode (a step whose mode differs from the step before): the steps until the
    predicted mode first equals the new mode, None where it never does before the next switch (or the end)."""
    true_modes, predicted_modes = np.asarray(true_modes), np.asarray(predicted_modes)
    if true_modes.shape != predicted_modes.shape or true_modes.ndim != 1:
        raise ValueError(f"need two equal-length sequences, got {true_modes.shape} and {predicted_modes.shape}")
    switches = [int(t) for t in np.flatnonzero(true_modes[1:] != true_modes[:-1]) + 1]
    latencies = []
    for start, end in zip(switches, [*switches[1:], len(true_modes)]):
        hits = np.flatnonzero(predicted_modes[start:end] == true_modes[start])
        latencies.append(int(hits[0]) if len(hits) else None)
    return latencies


class ModeRecordingPolicy(PolicyController):
    """A policy that also logs, per step, the task's true mode and its mode head's prediction (None without one)."""

    def reset(self, env) -> None:
        super().reset(env)
        self.env, self.true_modes, self.predicted_modes = env, [], []

    def __call__(self, obs: dict) -> np.ndarray:
        self.task = self.env.unwrapped.task_description  # the return instruction is spoken mid-episode
        action, mode = self.runner.act(obs, self.task, with_mode=True)
        self.true_modes.append(self.env.unwrapped.task_rules.mode)  # the mode this step runs in
        self.predicted_modes.append(mode)
        return action

    def latencies(self) -> list[int | None] | None:
        if not self.predicted_modes or self.predicted_modes[0] is None:
            return None
        return switch_latencies(self.true_modes, self.predicted_modes)


def leader_target(env) -> np.ndarray:
    """Role switching's goal as leader: the TCP that puts the marker's tip over the sheet's centre, pen lifted."""
    task, sim = env.unwrapped.task_rules, env.unwrapped.sim
    tip_over_sheet = task.sheet + np.array([0.0, 0.0, WRITING_HEIGHT + PEN_LIFT])
    return tip_over_sheet - (sim.marker_tip() - sim.ee_pos)


class WritingPhaseOnly:
    """A pHRI controller in physical interaction, the expert outside it (CONTROLLER_NOTE).

    The controller is reset at the handover, so it holds the orientation and the closed gripper it finds there.
    """

    def __init__(self, controller):
        self.controller, self.expert = controller, ExpertController()

    def reset(self, env) -> None:
        self.env, self.physical = env, False
        self.expert.reset(env)

    def __call__(self, obs: dict) -> np.ndarray:
        physical = self.env.unwrapped.task_rules.mode == MODE_PHYSICAL
        if physical and not self.physical:  # the handover: the controller takes the marker
            if isinstance(self.controller, baselines.RoleSwitchingController):
                self.controller.target = leader_target(self.env)
            self.controller.reset()
        self.physical = physical
        return self.controller(obs) if physical else self.expert(obs)


def writing_episode(trace, latencies: list[int | None] | None) -> dict:
    """One episode's figures: phri_eval's over the physical ticks (None without any), the task's tracking error."""
    metrics = {k: _json_float(v) if isinstance(v, float) else v for k, v in episode_metrics(trace).items()}
    metrics["handed_over"] = float(trace.physical.any())
    if not trace.physical.any():  # no writing phase to score (W would read 0 J)
        metrics.update(dict.fromkeys(PHRI_KEYS))
    writing = trace.info.get("writing")  # present once the human has let go of the marker
    metrics["tracking_error_mm"] = _json_float(writing["tracking_error_m"] * 1000) if writing else None
    detected = [lat for lat in latencies or [] if lat is not None]
    metrics["switch_latencies"] = latencies
    metrics["switch_latency_steps"] = float(np.mean(detected)) if detected else None
    metrics["missed_switches"] = None if latencies is None else latencies.count(None)
    return metrics


def run_writing_comparison(checkpoints: dict, seeds, profiles, device: str = "cpu", progress: bool = True,
                           max_steps: int | None = None, held_out_letter: str | None = None,
                           held_out_methods: tuple[str, ...] = ("IDAGC",), references: bool = True) -> dict:
    """Roll out every checkpoint ({row: pretrained_model dir}) and, with `references`, the pHRI controllers and
    the expert, on the same episodes.

    `held_out_letter` adds a row "<method>, held-out letter" for each of `held_out_methods` among the
    checkpoints, on episodes that write only that letter. Returns JSON-serialisable {"rows": per method and
    profile, "episodes": per episode, ...}; `max_steps` shortens episodes (tests), None keeps the task's 320.
    """
    from .policy_runner import PolicyRunner

    seeds, profiles = _check_inputs(seeds, profiles)
    methods = {}  # name -> (controller, env options)
    for name, checkpoint in checkpoints.items():
        runner = PolicyRunner(checkpoint, device)
        env_options = {"render_cameras": runner.needs_cameras, "image_size": runner.image_size or 128}
        methods[name] = (ModeRecordingPolicy(runner), env_options)
        if held_out_letter and name in held_out_methods:
            methods[f"{name}, held-out letter"] = (ModeRecordingPolicy(runner),
                                                   {**env_options, "task_options": {"letters": held_out_letter}})
    if references:
        no_cameras = {"render_cameras": False}
        methods["full-time admittance"] = (WritingPhaseOnly(baselines.AdmittanceController()), no_cameras)
        methods["role switching"] = (WritingPhaseOnly(baselines.RoleSwitchingController()), no_cameras)
        methods["expert (privileged)"] = (ExpertController(), no_cameras)
    episodes = []
    for method, profile, seed, env, trace, seconds in rollouts(GYM_ID, methods, profiles, seeds, max_steps, progress,
                                                               "writing rollouts"):
        controller = methods[method][0]
        latencies = controller.latencies() if isinstance(controller, ModeRecordingPolicy) else None
        episodes.append({"method": method, "profile": profile, "seed": seed,
                         "letter": env.unwrapped.task_rules.letter, **writing_episode(trace, latencies),
                         "wall_s": round(seconds, 2)})
    return {"task": GYM_ID, "checkpoints": {k: str(v) for k, v in checkpoints.items()}, "seeds": seeds,
            "profiles": profiles, "held_out_letter": held_out_letter, "max_steps": max_steps,
            "rows": summarize(episodes, WRITING_KEYS), "episodes": episodes}
