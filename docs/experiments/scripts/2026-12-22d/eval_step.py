"""lerobot-eval (LeRobot's own, no patch) of one saved training step of a CPU-size run, 50 episodes per task
through the report's eval stage, two tasks at a time (the step-2400 runs: one at a time, two such runs side
by side); writes OUT/step_STEP.json in ab_table.py's arm format ({"": {task: [[0/1 per episode]]}}) and
prints each task's success and progress.

    python eval_step.py OUT RUN_DIR STEP ROW
"""
import json
import sys
from dataclasses import replace
from pathlib import Path

from idagc_bench import cli
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU

out, run_dir, step, row = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
checkpoint = run_dir / "checkpoints" / f"{step:06d}" / "pretrained_model"
results = cli.stage_eval(Runner(out), replace(CPU, parallel_evals=2), out, checkpoint, row, "cpu")
(out / f"step_{step}.json").write_text(json.dumps({"": {t: [r["episode_successes"]] for t, r in results.items()}}))
for task, r in results.items():
    print(row, step, task, r["success"], round(r["progress"], 1), flush=True)
