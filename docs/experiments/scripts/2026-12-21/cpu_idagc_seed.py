"""One IDAGC training seed of the CPU size through the report's own stages, into the report's folder layout
(a later `idagc-report --size cpu --out OUT` reuses what this made): record, split, train, lerobot-eval on
every task and the held-out letter, then the pHRI and writing comparisons of that checkpoint.

    python cpu_idagc_seed.py OUT
"""
import json
import sys
from dataclasses import replace
from pathlib import Path

from idagc_bench import cli
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU

out = Path(sys.argv[1])
# Alone on the cores: the one training on both, its evaluations two side by side; the paper-acting rows wait.
size = replace(CPU, methods=("IDAGC",), repeat_seeds=(), train_threads=2, parallel_evals=2, eval_paper_acting=False)
runner = Runner(out)
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)
checkpoint, rows = cli._train_and_evaluate(runner, size, out, root, split, "IDAGC", cli.TRAIN_SEED, "cpu", None)
print("RESULT", json.dumps({row: {t: r["success"] for t, r in res.items()} for row, res in rows.items()}), flush=True)
import torch

torch.set_num_threads(2)
phri = cli.stage_phri(runner, size, out, checkpoint, "cpu")
print("PHRI done", flush=True)
writing = cli.stage_writing(runner, size, out, {"IDAGC": checkpoint}, "cpu")
print("WRITING done", flush=True)
