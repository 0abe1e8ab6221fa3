"""Intermediate checkpoints of a writing_scene.py run (--steps=N keeps its thirds), 20 WritingAssist episodes each:
marker out %, success % and the per-episode stage share.

    python writing_curve.py OUT STEP [STEP ...]     # e.g. OUT 002000 004000
"""
import json
import sys
from dataclasses import replace
from pathlib import Path

from idagc_bench import cli
from idagc_bench.runner import Runner
from idagc_bench.sizes import QUICK, WRITING, slug
from lerobot_env_ur5hrc.tasks.writing_assist import WritingAssist

FIRST_STAGE = 1 / len(WritingAssist.stages)  # the env's reward is the share of stages reached

out = Path(sys.argv[1])
size = replace(QUICK, tasks=(WRITING,), eval_episodes=20, train_threads=1, parallel_evals=1)
runner = Runner(out)
for step in sys.argv[2:]:
    method = f"IDAGC seed 1000 at step {step}"
    cli.stage_eval(runner, size, out, out / "train/idagc/checkpoints" / step / "pretrained_model", method, "cpu")
    m = json.loads((out / "eval" / slug(method) / WRITING / "eval_info.json").read_text())["per_task"][0]["metrics"]
    n = len(m["max_rewards"])
    print("RESULT", step, 100 * sum(r >= FIRST_STAGE for r in m["max_rewards"]) / n,
          100 * sum(m["successes"]) / n, m["max_rewards"], flush=True)
