"""LeRobot's ACT at the CPU size through the report's own stages (recording, split, lerobot-train with the
report's ACT flags, lerobot-eval 50 episodes per task), one seed after another on THREADS threads.
With --trainable-norm, lerobot-train and lerobot-eval run through act_trainable_norm.py.
Writes OUT/arm.json in ab_table.py's format ({row: {task: [episodes per seed]}}).

    python act_arm.py OUT THREADS [--trainable-norm] SEED [SEED ...]
"""
import json
import sys
from dataclasses import replace
from pathlib import Path

from idagc_bench import cli
from idagc_bench.results import bootstrap_interval
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU

out, threads = Path(sys.argv[1]), int(sys.argv[2])
trainable_norm = "--trainable-norm" in sys.argv[3:]
seeds = [int(s) for s in sys.argv[3:] if s != "--trainable-norm"]
size = replace(CPU, methods=("ACT",))
runner = Runner(out)
if trainable_norm:
    patched = str(Path(__file__).with_name("act_trainable_norm.py"))
    run = runner.run

    def run_patched(name, args, *rest, **kwargs):
        if args[0] in ("lerobot-train", "lerobot-eval"):
            args = [sys.executable, patched, *args]
        return run(name, args, *rest, **kwargs)

    runner.run = run_patched
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)
rows = {}
for seed in seeds:
    rows.update(cli._train_and_evaluate(runner, size, out, root, split, "ACT", seed, "cpu", threads=threads)[1])
    arm = {"": {task: [rows[cli.seed_row("ACT", s)][task]["episode_successes"] for s in seeds if
                       cli.seed_row("ACT", s) in rows] for task in size.tasks}}
    (out / "arm.json").write_text(json.dumps(arm))
    row = rows[cli.seed_row("ACT", seed)]
    print("ACT seed", seed, {t: (r["success"], r["progress"]) for t, r in row.items()}, flush=True)
for task, per_seed in arm[""].items():
    print(task, bootstrap_interval(per_seed), flush=True)
