"""The "WritingAssist recorded twice" arm of an A/B at the CPU size, through the report's own stages: the CPU
size's recording with WritingAssist named twice in record_tasks (80 of its episodes instead of 40, the other
tasks 40 each), its split, IDAGC with seeds 1000, 1001, 1002 side by side (one thread each), lerobot-eval 50
episodes per task and seed, and the held-out letter. The other arm is 2026-12-24-dart-finishes-ab.md's B
(main's code, every task once). Runs on 6fa5d07: the option it sets, RunSize.record_tasks, was removed
after this run (2026-12-24-writing-twice-ab.md).

    python writing_share_ab.py OUT
"""
import json
import sys
from dataclasses import replace
from pathlib import Path

from idagc_bench import cli
from idagc_bench.results import bootstrap_interval
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU, TASKS, WRITING

out = Path(sys.argv[1])
size = replace(CPU, methods=("IDAGC",), acting_ablations=False, parallel_runs=3,
               record_tasks=(*TASKS, WRITING, WRITING))
runner = Runner(out)
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)
rows = cli.stage_methods(runner, size, out, root, split, "cpu").evaluations
for row_name in ("IDAGC", cli.HELD_OUT_LETTER_ROW):
    seeds = [cli.seed_row(row_name, seed) for seed in size.train_seeds]
    for task in next(iter(rows[r] for r in seeds)):
        per_seed = [rows[r][task]["episode_successes"] for r in seeds]
        print(row_name, task, [rows[r][task]["success"] for r in seeds], bootstrap_interval(per_seed), flush=True)
(out / "writing_share_ab.json").write_text(json.dumps(rows, indent=1))
