"""Does the human's force lead the handle's motion at an intent change? PHRIObstacle's physical interaction,
physics only (no cameras), 100 Hz ticks, for three robots: the privileged expert that records the data (it
tracks the human's plan 0.15 s ahead), full-time admittance (it moves only when pushed, as a kinesthetic
demonstration would), and admittance with a human who loads the handle toward where it will be `lead` s later.

For each intent change (the plan's restart time t_c, the label the intent tables use) the new direction u is
the plan's mean velocity over t_c + 0.2..0.5 s; the force (a centred mean over FORCE_WINDOW = 5 ticks, so at
most 20 ms of look-ahead) and the handle velocity are projected on u, and each signal's turn is the first time
after t_c - 0.3 s at which its change since t_c - 0.3 s reaches half of its largest change before the next
intent change (at most t_c + 1 s). A force-reading predictor can lead a kinematic one by at most
t_turn(velocity) - t_turn(force).

    python force_lead.py [SEEDS_PER_PROFILE]
"""
import sys

import gymnasium as gym
import numpy as np

from lerobot_env_ur5hrc.experts import make_expert  # importing the package registers its gym ids
from lerobot_env_ur5hrc.human import PROFILES, ScriptedHuman
from lerobot_env_ur5hrc.sim import CONTROL_DT, TICKS_PER_STEP
from lerobot_env_ur5hrc.tasks.base import MODE_PHYSICAL
from idagc_bench.phri_controllers import FORCE_WINDOW, AdmittanceController

SEEDS = int(sys.argv[1]) if len(sys.argv) > 1 else 6
_intended = ScriptedHuman.intended


def human_leads_by(lead: float) -> None:
    """f_h = K (p*(t + lead) - x) + D (v*(t + lead) - xdot): while coupled only the force reads `intended`
    (the expert, the redirects and the labels read `latent`), so this moves the push ahead of the plan."""
    ScriptedHuman.intended = (lambda self, t: _intended(self, t + lead)) if lead else _intended


def episode(robot: str, profile: str, seed: int) -> list[dict]:
    env = gym.make("lerobot_env_ur5hrc/PHRIObstacle-v0", human_profile=profile, render_cameras=False)
    obs, info = env.reset(seed=seed)
    task = env.unwrapped.task_rules
    act = make_expert(env) if robot == "expert" else AdmittanceController()  # both start fresh
    ticks_t, f_h, pos, plan_v = [], [], [], []
    for _ in range(200):
        obs, _, terminated, truncated, info = env.step(act(obs))
        if info["mode"] != MODE_PHYSICAL:  # the coupled phase only
            break
        t_end = info["time"]
        ticks_t += [t_end - CONTROL_DT * (TICKS_PER_STEP - 1 - k) for k in range(TICKS_PER_STEP)]
        f_h.append(info["f_h_ticks"]), pos.append(info["ee_pos_ticks"])
        plan_v += [task.human.latent(t)[1] for t in ticks_t[-TICKS_PER_STEP:]]
        if terminated or truncated:
            break
    env.close()
    t, f, x, v_plan = np.array(ticks_t), np.concatenate(f_h), np.concatenate(pos), np.array(plan_v)
    v = np.gradient(x, CONTROL_DT, axis=0)
    f = np.apply_along_axis(lambda c: np.convolve(c, np.ones(FORCE_WINDOW) / FORCE_WINDOW, mode="same"), 0, f)
    changes = sorted(task.human.intent_change_times)
    out = []
    for i, tc in enumerate(changes):
        end = min(tc + 1.0, changes[i + 1] if i + 1 < len(changes) else np.inf, t[-1])
        after = (t >= tc + 0.2) & (t <= min(tc + 0.5, end))
        window = (t >= tc - 0.3) & (t <= end)
        if after.sum() < 10 or window.sum() < 40:
            continue
        u = v_plan[after].mean(axis=0)
        if np.linalg.norm(u) < 0.02:  # the plan barely moves: no direction to turn to
            continue
        u /= np.linalg.norm(u)
        turn = {}
        for name, signal in (("force", f @ u), ("velocity", v @ u)):
            s = signal[window] - signal[window][0]
            k = int(np.argmax(np.abs(s) >= 0.5 * np.abs(s).max()))
            turn[name] = t[window][k] - tc
        out.append({"profile": profile, "seed": seed, **turn})
    return out


rows = []
for robot, lead in (("expert", 0.0), ("admittance", 0.0), ("admittance", 0.2)):
    human_leads_by(lead)
    events = [e for p in PROFILES for s in range(SEEDS) for e in episode(robot, p, 100000 + s)]
    force, velocity = (np.array([e[k] for e in events]) * 1000 for k in ("force", "velocity"))
    lead_ms = velocity - force
    rows.append((robot, lead, len(events), np.median(force), np.median(velocity), np.median(lead_ms),
                 np.mean(lead_ms > 0)))
print("| robot | human's push ahead of its plan, s | intent changes | force turns, ms after t_c | "
      "velocity turns, ms | force leads by, ms (median) | share where the force turns first |")
print("|---|---|---|---|---|---|---|")
for robot, lead, n, f, v, d, share in rows:
    print(f"| {robot} | {lead} | {n} | {f:.0f} | {v:.0f} | {d:.0f} | {share:.2f} |")
