"""The approach-noise arm of an A/B at the CPU size, through the report's own stages, on top of the goal head
(main's default since 860cea3): the report's recording made again on this branch (DART noise also on the
expert's approach to a grasp), its split, IDAGC with seeds 1000, 1001, 1002, all three side by side (one
thread each, so that all finish within one session), lerobot-eval 50 episodes per task and seed. The other arm
is the goal head's arm of 2026-12-21-goal-head-view-tokens-ab.md.

    python approach_noise_ab.py OUT
"""
import json
import sys
from dataclasses import replace
from pathlib import Path

from idagc_bench import cli
from idagc_bench.results import bootstrap_interval
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU

out = Path(sys.argv[1])
size = replace(CPU, methods=("IDAGC",), acting_ablations=False, parallel_runs=3)
runner = Runner(out)
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)
rows = cli.stage_methods(runner, size, out, root, split, "cpu").evaluations
for row_name in ("IDAGC", cli.HELD_OUT_LETTER_ROW):
    seeds = [cli.seed_row(row_name, seed) for seed in size.train_seeds]
    for task in next(iter(rows[r] for r in seeds)):
        per_seed = [rows[r][task]["episode_successes"] for r in seeds]
        print(row_name, task, [rows[r][task]["success"] for r in seeds], bootstrap_interval(per_seed), flush=True)
(out / "approach_noise_ab.json").write_text(json.dumps(rows, indent=1))
