"""One arm of an A/B at the CPU size, through the report's own stages: the report's recording and split,
IDAGC with seeds 1000, 1001, 1002 all three side by side (one thread each, so that they finish within one
session), lerobot-eval 50 episodes per task and seed, with IDAGC's CPU-size overrides updated by the JSON
argument. Writes OUT/arm.json in ab_table.py's format ({row: {task: [episodes per seed]}}).
Seeds given after the JSON train one after the other on 2 threads instead (an arm finished in a later session
on the same recording).

    python cpu_arm.py OUT '{"optimizer_lr": 0.001}' [SEED ...]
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
overrides = {**CPU.overrides, "idagc": {**CPU.overrides["idagc"], **json.loads(sys.argv[2])}}
size = replace(CPU, methods=("IDAGC",), acting_ablations=False, parallel_runs=3, overrides=overrides)
runner = Runner(out)
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)
train_seeds = [int(seed) for seed in sys.argv[3:]]
if train_seeds:
    rows = {}
    for seed in train_seeds:
        rows.update(cli._train_and_evaluate(runner, size, out, root, split, "IDAGC", seed, "cpu", threads=2)[1])
else:
    train_seeds = list(size.train_seeds)
    _, rows = cli.stage_methods(runner, size, out, root, split, "cpu")
arm = {}
for label, row_name in (("", "IDAGC"), ("held-out letter", cli.HELD_OUT_LETTER_ROW)):
    seeds = [cli.seed_row(row_name, seed) for seed in train_seeds]
    for task in rows[seeds[0]]:
        per_seed = [rows[r][task]["episode_successes"] for r in seeds]
        arm.setdefault(label, {})[task] = per_seed
        print(row_name, task, [rows[r][task]["success"] for r in seeds], bootstrap_interval(per_seed), flush=True)
(out / "arm.json").write_text(json.dumps(arm))
