"""IDAGC's acting in physical interaction, inference only: the HIE set-point's lookahead x the compliance
stiffness on one checkpoint, closed loop on PHRIObstacle, tuning seeds (from 200000, never the report's
100000..), every human profile; the report's pHRI figures per setting, with full-time admittance's W+.

    python acting_sweep.py CHECKPOINT OUT.json SEEDS_PER_PROFILE LOOKAHEADS STIFFNESSES
    e.g. python acting_sweep.py CKPT sweep.json 4 0.1,0.2,0.3 300,500
"""
import json
import sys

import torch

from idagc_bench import phri_controllers
from idagc_bench.phri_eval import GYM_ID, PolicyController, episode_metrics, rollouts, summarize
from idagc_bench.policy_runner import PolicyRunner

torch.set_num_threads(1)
checkpoint, out, per_profile = sys.argv[1], sys.argv[2], int(sys.argv[3])
lookaheads = [float(v) for v in sys.argv[4].split(",")]
stiffnesses = [float(v) for v in sys.argv[5].split(",")]
profiles = ["nominal", "hesitant", "aggressive", "oscillatory", "conflicting"]
seeds = list(range(200000, 200000 + per_profile))
runner = PolicyRunner(checkpoint)
env_options = {"render_cameras": runner.needs_cameras, "image_size": runner.image_size or 128}
methods = {"full-time admittance": (phri_controllers.AdmittanceController(), {"render_cameras": False})}
for lookahead in lookaheads:
    for stiffness in stiffnesses:
        overrides = {"acting.intent_setpoint_lookahead_s": lookahead, "acting.compliance_stiffness": stiffness}
        methods[f"lookahead {lookahead} s, {stiffness:.0f} N/m"] = (
            PolicyController(PolicyRunner(checkpoint, "cpu", overrides)), env_options)
episodes = []
for method, profile, seed, _, trace, _ in rollouts(GYM_ID, methods, profiles, seeds, None, True, "sweep"):
    episodes.append({"method": method, "profile": profile, "seed": seed, **episode_metrics(trace)})
rows = [r for r in summarize(episodes) if r["profile"] == "all"]
for r in rows:
    print(f"{r['method']:32s} theta {r['theta_deg']:6.1f} mu {r['mu']:.2f} W+ {r['w_pos_j']:5.2f} "
          f"success {r['success_rate']:.2f}", flush=True)
with open(out, "w") as f:
    json.dump({"checkpoint": checkpoint, "seeds": seeds, "profiles": profiles, "rows": rows}, f, indent=1,
              default=float)
