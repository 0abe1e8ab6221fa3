"""The quick size's training and evaluation with another lerobot-train seed and, optionally, policy overrides,
on a report's recording.

    python quick_seed.py OUT SEED ['{"extras.intent_pretrain_steps": 500}']
    # OUT/data: the quick report's recording (a link to it will do)
"""
import json
import sys
from dataclasses import replace
from pathlib import Path

from idagc_bench import cli
from idagc_bench.runner import Runner
from idagc_bench.sizes import QUICK

out, seed = Path(sys.argv[1]), int(sys.argv[2])
extra = json.loads(sys.argv[3]) if len(sys.argv) > 3 else {}
size = replace(QUICK, train_threads=1, parallel_evals=1,  # beside other work: one core
               overrides={"idagc": {**QUICK.overrides["idagc"], **extra}})
runner = Runner(out)
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)
checkpoint = cli.stage_train(runner, size, out, root, "IDAGC", "cpu", split["train_episodes"], seed)
results = cli.stage_eval(runner, size, out, checkpoint, f"IDAGC seed {seed}", "cpu")
print("RESULT", seed, extra, json.dumps({task: r["success"] for task, r in results.items()}), flush=True)
