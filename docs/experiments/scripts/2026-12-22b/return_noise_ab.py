"""The return-noise arm of an A/B at the CPU size (issue 25), through the report's own stages: on a worktree
with `return_noise_ab.patch` applied (the recorder's DART noise also on WritingAssist's way back over the
slot), the report's recording made again, its split, IDAGC with seeds 1000, 1001, 1002 side by side (one
thread each), lerobot-eval 50 episodes per task and seed. The other arm is the CPU report's IDAGC rows
(2026-12-22-approach-noise-ab.md, docs/experiments/data/2026-12-22-approach-noise-arm.json).

    git worktree add W HEAD && git -C W apply docs/experiments/scripts/2026-12-22b/return_noise_ab.patch
    PYTHONPATH=W:W/envs:W/bench python return_noise_ab.py OUT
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
size = replace(CPU, methods=("IDAGC",), eval_paper_acting=False, parallel_runs=3)
runner = Runner(out)
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)
_, rows = cli.stage_methods(runner, size, out, root, split, "cpu")
for row_name in ("IDAGC", cli.HELD_OUT_LETTER_ROW):
    seeds = [cli.seed_row(row_name, seed) for seed in size.train_seeds]
    for task in next(iter(rows[r] for r in seeds)):
        per_seed = [rows[r][task]["episode_successes"] for r in seeds]
        print(row_name, task, [rows[r][task]["success"] for r in seeds], bootstrap_interval(per_seed), flush=True)
(out / "return_noise_ab.json").write_text(json.dumps(rows, indent=1))
