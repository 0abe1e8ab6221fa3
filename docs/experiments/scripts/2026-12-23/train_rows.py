"""Given repeated-seed runs of the CPU report, trained and evaluated side by side (one thread each) through
the report's own stages in its work-directory layout (OUT), then kept in KEPT as `idagc-report --kept-runs
KEPT` keeps them. A run already trained and evaluated in OUT is only kept (the stages find their outputs).
It lets a session choose which runs to spend its cores on; the report takes the runs in its own order.

    python train_rows.py OUT KEPT METHOD:SEED [METHOD:SEED ...]

Seed 1000's runs are refused: the report keeps them with their WritingAssist episodes, which this skips.
"""
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from idagc_bench import cli, kept_runs
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU, TRAIN_SEED

out, kept = Path(sys.argv[1]), Path(sys.argv[2])
runs = [(arg.rsplit(":", 1)[0], int(arg.rsplit(":", 1)[1])) for arg in sys.argv[3:]]
if any(seed == TRAIN_SEED for _, seed in runs):
    sys.exit(f"train_rows.py: seed {TRAIN_SEED}'s runs are the report's own: run idagc-report --kept-runs")
runner = Runner(out)
root = cli.stage_record(runner, CPU, out)
split = cli.stage_split(runner, CPU, out, root)


def train(method: str, seed: int) -> None:
    expected = kept_runs.fingerprint(CPU, method, seed, split["train_episodes"])  # the code that trains it
    rows = cli._train_and_evaluate(runner, CPU, out, root, split, method, seed, "cpu", 1)[1]
    print(kept_runs.save(kept, method, seed, expected, {"rows": rows}), flush=True)
    for row, per_task in rows.items():
        print(row, {task: (r["success"], round(r["progress"], 1)) for task, r in per_task.items()}, flush=True)


with ThreadPoolExecutor(max_workers=CPU.parallel_runs) as pool:
    for future in [pool.submit(train, method, seed) for method, seed in runs]:
        future.result()
