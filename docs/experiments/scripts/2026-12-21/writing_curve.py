"""Intermediate checkpoints of a writing_scene.py run (--steps=N keeps its thirds), 20 WritingAssist episodes each:
marker out %, success % and the per-episode stage share.

    python writing_curve.py OUT STEP [STEP ...]     # e.g. OUT 002000 004000
"""
import json, sys
from dataclasses import replace
from pathlib import Path
from idagc_bench import cli
from idagc_bench.runner import Runner
from idagc_bench.sizes import QUICK, WRITING, slug
out = Path(sys.argv[1]); size = replace(QUICK, tasks=(WRITING,), eval_episodes=20, train_threads=1, parallel_evals=1)
for step in sys.argv[2:]:
    method = f"IDAGC seed 1000 at step {step}"
    cli.stage_eval(Runner(out), size, out, out / "train/idagc/checkpoints" / step / "pretrained_model", method, "cpu")
    m = json.loads((out / "eval" / slug(method) / WRITING / "eval_info.json").read_text())["per_task"][0]["metrics"]
    print("RESULT", step, sum(r >= 0.25 for r in m["max_rewards"]) * 5, sum(m["successes"]) * 5, m["max_rewards"], flush=True)
