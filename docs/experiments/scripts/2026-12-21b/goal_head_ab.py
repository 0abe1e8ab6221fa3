"""The goal-head arm of an A/B at the CPU size, through the report's own stages: the report's recording
(re-recorded here, now with the intent.goal labels: every other column is bit-equal) and split, IDAGC with
`--policy.extras.goal_weight=W` and seeds 1000, 1001, 1002 (two side by side), lerobot-eval 50 episodes per
task and seed. The other arm is the CPU report's own IDAGC rows.

    python goal_head_ab.py OUT [W]   # W: 1.0 unless given
"""
import json
import sys
from dataclasses import replace
from pathlib import Path

from idagc_bench import cli
from idagc_bench.results import bootstrap_interval
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU

out, weight = Path(sys.argv[1]), float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
overrides = {**CPU.overrides, "idagc": {**CPU.overrides["idagc"], "extras.goal_weight": weight}}
size = replace(CPU, methods=("IDAGC",), overrides=overrides, eval_paper_acting=False)
runner = Runner(out)
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)
_, rows = cli.stage_methods(runner, size, out, root, split, "cpu")
seeds = [cli.seed_row("IDAGC", seed) for seed in size.train_seeds]
for task in size.tasks:
    per_seed = [rows[row][task]["episode_successes"] for row in seeds]
    print(task, [rows[row][task]["success"] for row in seeds], bootstrap_interval(per_seed), flush=True)
(out / "goal_head_ab.json").write_text(json.dumps(rows, indent=1))
