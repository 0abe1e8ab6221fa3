"""Physical-interaction quality, the paper's Fig. 5: IDAGC vs full-time admittance vs role switching.

Closed-loop rollouts on PHRIObstacle-v0 with held-out seeds (>= 100000, never
recorded), per human profile. Metrics (lerobot_env_ur5hrc/metrics.py) at 100 Hz
from the simulator's per-tick histories (`info["f_h_ticks"]`, `f_r_ticks`,
`ee_pos_ticks`):

* theta (deg), I_ASST (N), mu, W and W+ (J), every method over the same window:
  the ticks of steps the task ran in physical interaction (its true mode 2), as
  `PHASE_WINDOW` says in the report (the paper scores full-time admittance over
  the whole run);
* success: the task's own `is_success` (TCP at B after the release, no obstacle contact).

Per-episode values are averaged over episodes (each episode weighs the same).

    result = run_phri_comparison(checkpoint, seeds=range(100000, 100010), profiles=["nominal"])
    plot_phri(result["traces"], "report/phri.png")

or from the shell (JSON, PNG and a markdown table):

    python -m idagc_bench.phri_eval CHECKPOINT --seeds 100000:100010 --out phri.json --plot phri.png
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np
from tqdm.auto import tqdm

import lerobot_env_ur5hrc  # noqa: F401  (registers the gym ids)
from lerobot_env_ur5hrc.experts import make_expert
from lerobot_env_ur5hrc.human import PROFILES, get_profile
from lerobot_env_ur5hrc.metrics import MIN_FORCE_N, assistance_level, interaction_angle, phri_summary
from lerobot_env_ur5hrc.tasks.base import MODE_PHYSICAL

from . import phri_controllers as baselines
from .sizes import PAPER_ACTING

GYM_ID = "lerobot_env_ur5hrc/PHRIObstacle-v0"
HELD_OUT_SEED_START = 100_000  # the recorder's seeds stay below this
TICK_DT = 0.01  # s, one controller tick (100 Hz)
METRIC_KEYS = ("theta_deg", "i_asst_n", "mu", "w_j", "w_pos_j", "success")
PHASE_WINDOW = "the 100 Hz ticks of the steps the task ran in physical interaction (its true mode), for every method"
DEFINITIONS = (
    "theta = mean over the window of arccos(f_r . f_h / (|f_r| |f_h|)) where both forces exceed the "
    f"{MIN_FORCE_N} N noise floor; I_ASST = mean of f_r . f_h / |f_h| where |f_h| exceeds it; "
    "mu = T(theta < 90 deg) / T over the samples where the human pushes (|f_h| above the floor), a push the "
    "robot does not answer (|f_r| below the floor) counting as not assisting; W = integral of f_h . dx (signed: "
    "negative where the robot drags the human); W+ = integral of max(f_h . v, 0) dt, the human's effort, "
    "the figure to rank by (a negative W never ranks best)."
)


@dataclass
class EpisodeTrace:
    """One episode at 100 Hz: human force, robot force, TCP position (T, 3) and the mode of each tick."""

    f_h: np.ndarray
    f_r: np.ndarray
    x: np.ndarray
    mode: np.ndarray
    success: bool
    steps: int
    info: dict  # the last step's (e.g. WritingAssist's "writing" figures)

    @property
    def physical(self) -> np.ndarray:
        return self.mode == MODE_PHYSICAL


def rollout(env: gym.Env, controller, seed: int) -> EpisodeTrace:
    """Run one episode; `controller` has `reset(env)` and `controller(obs) -> (7,) action`."""
    obs, info = env.reset(seed=seed)
    controller.reset(env)
    parts: dict[str, list] = {"f_h": [], "f_r": [], "x": [], "mode": []}
    steps, done = 0, False
    while not done:
        mode_during_step = info["mode"]  # `info` after a step reports the mode the step ended in
        obs, _, terminated, truncated, info = env.step(controller(obs))
        steps += 1
        done = terminated or truncated
        parts["f_h"].append(info["f_h_ticks"])
        parts["f_r"].append(info["f_r_ticks"])
        parts["x"].append(info["ee_pos_ticks"])
        parts["mode"].append(np.full(len(info["f_h_ticks"]), mode_during_step))
    return EpisodeTrace(**{k: np.concatenate(v) for k, v in parts.items()}, success=bool(info["is_success"]),
                        steps=steps, info=info)


def episode_metrics(trace: EpisodeTrace) -> dict:
    """theta, I_ASST, mu, W and W+ over the physical-interaction ticks (PHASE_WINDOW)."""
    phys = trace.physical
    summary = phri_summary(trace.f_h[phys], trace.f_r[phys], trace.x[phys], dt=TICK_DT)
    return {
        **{k: summary[k] for k in ("theta_deg", "i_asst_n", "mu", "w_j", "w_pos_j")},
        "success": float(trace.success),
        "steps": trace.steps, "phri_s": round(float(phys.sum()) * TICK_DT, 2),
    }


def time_series(trace: EpisodeTrace) -> dict:
    """theta and I_ASST per tick over the episode (None where undefined), for the Fig. 5 plot."""
    return {
        "time_s": (np.arange(1, len(trace.mode) + 1) * TICK_DT).round(3).tolist(),
        "theta_deg": _json_floats(interaction_angle(trace.f_r, trace.f_h)),
        "i_asst_n": _json_floats(assistance_level(trace.f_r, trace.f_h)),
        "mode": trace.mode.astype(int).tolist(),
    }


def summarize(episodes: list[dict], keys: tuple[str, ...] = METRIC_KEYS) -> list[dict]:
    """Mean over episodes of each of `keys` per (method, profile), plus each method over all profiles ("all")."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for e in episodes:
        groups.setdefault((e["method"], e["profile"]), []).append(e)
        groups.setdefault((e["method"], "all"), []).append(e)
    rows = []
    for (method, profile), group in groups.items():
        row = {"method": method, "profile": profile, "episodes": len(group)}
        for key in keys:
            values = np.array([np.nan if e[key] is None else e[key] for e in group], dtype=float)
            mean = np.nanmean(values) if (~np.isnan(values)).any() else np.nan
            row["success_rate" if key == "success" else key] = _json_float(mean)
        rows.append(row)
    return rows


class PolicyController:
    """A saved LeRobot policy (through PolicyRunner) behind the controllers' reset(env) / call(obs) interface."""

    def __init__(self, runner):
        self.runner = runner
        self.task = ""

    def reset(self, env) -> None:
        self.runner.reset()
        self.task = env.unwrapped.task_description

    def __call__(self, obs: dict) -> np.ndarray:
        return self.runner(obs, self.task)


class ExpertController:
    """The recorder's scripted expert, which reads the human's latent intent (privileged): the teacher IDAGC
    imitates, so its row is what a perfect imitation would score in this simulator."""

    def reset(self, env) -> None:
        self.expert = make_expert(env)
        self.expert.reset()

    def __call__(self, obs: dict) -> np.ndarray:
        return self.expert(obs)


def _check_inputs(seeds, profiles) -> tuple[list[int], list[str]]:
    seeds, profiles = [int(s) for s in seeds], list(profiles)
    if not seeds or not profiles:
        raise ValueError(f"need at least one seed and one profile, got seeds={seeds} profiles={profiles}")
    recorded = [s for s in seeds if s < HELD_OUT_SEED_START]
    if recorded:
        raise ValueError(f"seeds {recorded} may be in the training recording: use held-out seeds "
                         f">= {HELD_OUT_SEED_START}")
    for profile in profiles:
        get_profile(profile)  # raises with the list of valid profiles
    return seeds, profiles


def _acting_variants(runner, checkpoint, device: str, env_options: dict) -> dict:
    """The same IDAGC checkpoint with its acting switches of physical interaction turned off one at a time,
    and all at once (the temporal ensemble of the action head's set-points, as in the paper): what each
    switch adds, side by side. The defaults (0.1 s, 500 N/m, newest chunk) were chosen on seeds 200000..
    200003 x 5 profiles (never the report's) among lookahead {0.05, 0.1, 0.15, 0.3} s x stiffness
    {150, 300, 500, 800} N/m."""
    from .policy_runner import PolicyRunner

    config = runner.config
    if config.type != "idagc":
        return {}
    variants = {}
    acting = config.acting
    if acting.intent_setpoint_lookahead_s is not None:
        variants[f"IDAGC without intent set-point ({acting.intent_setpoint_lookahead_s} s)"] = {
            "acting.intent_setpoint_lookahead_s": None}
    if acting.compliance_stiffness is not None:
        variants[f"IDAGC without compliance ({acting.compliance_stiffness:.0f} N/m)"] = {
            "acting.compliance_stiffness": None}
    if acting.newest_chunk_in_physical and config.temporal_ensemble_coeff is not None:
        variants["IDAGC without newest chunk (ensemble)"] = {"acting.newest_chunk_in_physical": False}
    if variants:
        variants["IDAGC, paper acting (ensemble, action head's set-points)"] = PAPER_ACTING
    return {name: (PolicyController(PolicyRunner(checkpoint, device, overrides)), env_options)
            for name, overrides in variants.items()}


def rollouts(gym_id: str, methods: dict, profiles: list[str], seeds: list[int], max_steps: int | None,
             progress: bool, desc: str):
    """Every method ({name: (controller, env options)}) on the same episodes, one env per method and profile:
    yields (method, profile, seed, env, trace, wall seconds of the rollout) with a progress bar."""
    limit = {} if max_steps is None else {"max_episode_steps": max_steps}
    with tqdm(total=len(methods) * len(profiles) * len(seeds), desc=desc, unit="episode",
              disable=not progress) as bar:
        for profile in profiles:
            for method, (controller, env_options) in methods.items():
                env = gym.make(gym_id, human_profile=profile, **env_options, **limit)
                bar.set_postfix_str(f"{method}, {profile}")
                for seed in seeds:
                    start = time.perf_counter()
                    trace = rollout(env, controller, seed)
                    yield method, profile, seed, env, trace, time.perf_counter() - start
                    bar.update()
                env.close()


def run_phri_comparison(checkpoint, seeds, profiles, device: str = "cpu", progress: bool = True,
                        max_steps: int | None = None, with_expert: bool = False,
                        acting_variants: bool = True) -> dict:
    """Roll out IDAGC (the checkpoint), full-time admittance and role switching on the same episodes.

    Returns JSON-serialisable {"rows": per method and profile, "episodes": per episode, "traces": one
    example episode per method (the first profile's first seed), "settings": what produced them}.
    `max_steps` shortens episodes (tests); None keeps the task's 200. `with_expert` adds the privileged
    scripted expert as a reference row ("expert (privileged)"); `acting_variants` adds IDAGC
    with its acting switches off.
    """
    from .policy_runner import PolicyRunner

    seeds, profiles = _check_inputs(seeds, profiles)
    runner = PolicyRunner(checkpoint, device)
    policy_env = {"render_cameras": runner.needs_cameras, "image_size": runner.image_size or 128}
    methods = {  # name -> (controller, env options); the baselines need no cameras
        "IDAGC": (PolicyController(runner), policy_env),
        **(_acting_variants(runner, checkpoint, device, policy_env) if acting_variants else {}),
        "full-time admittance": (baselines.AdmittanceController(), {"render_cameras": False}),
        "role switching": (baselines.RoleSwitchingController(), {"render_cameras": False}),
    }
    if with_expert:
        methods["expert (privileged)"] = (ExpertController(), {"render_cameras": False})
    episodes, traces = [], {}
    for method, profile, seed, _, trace, _ in rollouts(GYM_ID, methods, profiles, seeds, max_steps, progress,
                                                       "pHRI rollouts"):
        metrics = {k: _json_float(v) if isinstance(v, float) else v for k, v in episode_metrics(trace).items()}
        episodes.append({"method": method, "profile": profile, "seed": seed, **metrics})
        if method not in traces:
            traces[method] = {"profile": profile, "seed": seed, **time_series(trace)}
    return {
        "task": GYM_ID, "checkpoint": str(checkpoint), "seeds": seeds, "profiles": profiles,
        "rows": summarize(episodes), "episodes": episodes, "traces": traces,
        "settings": {
            "admittance_stiffness_n_per_m": baselines.ADMITTANCE_STIFFNESS,
            "admittance_velocity_lead_s": baselines.VELOCITY_LEAD,
            "force_window_samples": baselines.FORCE_WINDOW, "force_deadband_n": baselines.FORCE_DEADBAND,
            "switch_force_n": baselines.SWITCH_FORCE, "switch_hold_time_s": baselines.SWITCH_HOLD_TIME,
            "leader_speed_m_per_s": baselines.LEADER_SPEED, "max_steps": max_steps,
        },
    }


def _smooth(values: np.ndarray, window: int) -> np.ndarray:
    """NaN-aware moving average (NaN where the whole window is undefined)."""
    valid = ~np.isnan(values)
    kernel = np.ones(window)
    sums = np.convolve(np.where(valid, values, 0.0), kernel, mode="same")
    counts = np.convolve(valid.astype(float), kernel, mode="same")
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(counts > 0, sums / counts, np.nan)


def plot_phri(traces: dict, path, smooth_ticks: int = 10) -> Path:
    """Fig. 5: theta and I_ASST over one episode per method (physical-interaction ticks only), smoothed
    over `smooth_ticks` 100 Hz samples (one policy step) so the 10 Hz set-point ripple does not hide the trend."""
    from .plots import _save, plt

    if not traces:
        raise ValueError("plot_phri needs at least one method's trace")
    fig, (ax_theta, ax_asst) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for method, trace in traces.items():
        t = np.asarray(trace["time_s"])
        physical = np.asarray(trace["mode"]) == MODE_PHYSICAL
        for ax, key in ((ax_theta, "theta_deg"), (ax_asst, "i_asst_n")):
            values = np.array([np.nan if v is None else v for v in trace[key]], dtype=float)
            values[~physical] = np.nan
            ax.plot(t, _smooth(values, smooth_ticks), lw=1.3, label=method)
    ax_theta.axhline(90.0, color="0.6", ls=":", lw=1)
    ax_asst.axhline(0.0, color="0.6", ls=":", lw=1)
    first = next(iter(traces.values()))
    ax_theta.set(ylabel="theta (deg)", ylim=(0, 180),
                 title=f"PHRIObstacle, {first['profile']} human, seed {first['seed']}: physical interaction")
    ax_asst.set(xlabel="time (s)", ylabel="I_ASST (N)")
    ax_theta.legend(fontsize=8)
    return _save(fig, Path(path))


def _json_float(value) -> float | None:
    value = float(value)
    return None if np.isnan(value) else value


def _json_floats(values: np.ndarray) -> list:
    return [None if np.isnan(v) else round(float(v), 3) for v in values]


TABLE_COLUMNS = ("method", "profile", "episodes", "theta_deg", "i_asst_n", "mu", "w_j", "w_pos_j", "success_rate")


def markdown_table(rows: list[dict], columns: tuple[str, ...] = TABLE_COLUMNS) -> str:
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for row in sorted(rows, key=lambda r: (r["profile"] != "all", r["profile"], r["method"])):
        cells = ["-" if row[c] is None else f"{row[c]:.2f}" if isinstance(row[c], float) else str(row[c])
                 for c in columns]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _seed_range(text: str) -> list[int]:
    start, _, stop = text.partition(":")
    try:
        return list(range(int(start), int(stop))) if stop else [int(start)]
    except ValueError:
        raise argparse.ArgumentTypeError(f"seeds must be START:STOP or one integer, got {text!r}") from None


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="pHRI comparison (the paper's Fig. 5) on PHRIObstacle-v0")
    parser.add_argument("checkpoint", help="a lerobot-train pretrained_model directory")
    parser.add_argument("--seeds", type=_seed_range, default=_seed_range("100000:100010"),
                        help="held-out seeds START:STOP (default 100000:100010)")
    parser.add_argument("--profiles", nargs="+", default=list(PROFILES), help="human profiles (default: all)")
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--with-expert", action="store_true", help="add the privileged expert as a reference")
    parser.add_argument("--max-steps", type=int, default=None, help="cut episodes short (default: the task's 200)")
    parser.add_argument("--out", default=None, help="write the result JSON here")
    parser.add_argument("--plot", default=None, help="write the Fig. 5 PNG here")
    args = parser.parse_args(argv)
    result = run_phri_comparison(args.checkpoint, args.seeds, args.profiles, args.device,
                                 max_steps=args.max_steps, with_expert=args.with_expert)
    result["command"] = " ".join(["python -m idagc_bench.phri_eval", *(argv or sys.argv[1:])])
    if args.out:
        Path(args.out).write_text(json.dumps(result, allow_nan=False) + "\n")
    if args.plot:
        plot_phri(result["traces"], args.plot)
    print(markdown_table(result["rows"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
