"""One arm of an A/B at the CPU size through the report's own stages: the report's recording and split, IDAGC
with seeds 1000, 1001, 1002 side by side (one thread each), with the goal head's loss weighted GOAL_WEIGHT
(main: 1.0). WritingAssist and its held-out letter are evaluated first (50 lerobot-eval episodes per seed),
then the other tasks, so that the question's numbers land first.

    python goal_weight_ab.py OUT GOAL_WEIGHT
"""
import json
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path

from idagc_bench import cli
from idagc_bench.results import bootstrap_interval
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU, TASKS, WRITING, seed_row

out, goal_weight = Path(sys.argv[1]), float(sys.argv[2])
overrides = {**CPU.overrides, "idagc": {**CPU.overrides["idagc"], "extras.goal_weight": goal_weight}}
size = replace(CPU, methods=("IDAGC",), acting_ablations=False, overrides=overrides)
runner = Runner(out)
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)

with ThreadPoolExecutor(max_workers=len(size.train_seeds)) as pool:
    checkpoints = dict(zip(size.train_seeds, pool.map(
        lambda s: cli.stage_train(runner, size, out, root, "IDAGC", "cpu", split["train_episodes"], s, 1),
        size.train_seeds)))

jobs = [(cli.HELD_OUT_LETTER_ROW if letter else "IDAGC", task, letter) for task, letter in
        [(WRITING, False), (WRITING, True)] + [(t, False) for t in TASKS]]
rows: dict = {}
for row_name, task, letter in jobs:
    def evaluate(seed, row_name=row_name, task=task, letter=letter):
        flags = (f"--env.letters={size.held_out_letter}",) if letter else ()
        return cli.stage_eval(runner, size, out, checkpoints[seed], seed_row(row_name, seed), "cpu",
                              tasks=(task,), env_flags=flags)[task]
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(evaluate, size.train_seeds))
    for seed, result in zip(size.train_seeds, results):
        rows.setdefault(seed_row(row_name, seed), {})[task] = result
    print(row_name, task, [r["success"] for r in results],
          bootstrap_interval([r["episode_successes"] for r in results]), flush=True)
    (out / "goal_weight_ab.json").write_text(json.dumps(rows, indent=1))
