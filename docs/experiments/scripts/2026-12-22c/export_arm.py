"""An arm's lerobot-eval outcomes as ab_table.py's JSON ({row: {task: [[0/1 per episode] per seed]}}), from
whichever of the training seeds 1000, 1001, 1002 were evaluated on every task of the row.

    python export_arm.py OUT FILE [--seeds 1000 1001]
"""
import argparse
import json
from pathlib import Path

TASKS = ("PHRIObstacle-v0", "RemoteHandover-v0", "GuidedPlace-v0", "WritingAssist-v0")
ROWS = {"": "idagc", "held-out letter": "idagc_held_out_letter"}

parser = argparse.ArgumentParser()
parser.add_argument("out", type=Path)
parser.add_argument("file", type=Path)
parser.add_argument("--seeds", type=int, nargs="+", default=[1000, 1001, 1002])
args = parser.parse_args()
arm = {}
for label, run in ROWS.items():
    for task in TASKS:
        per_seed = []
        for seed in args.seeds:
            info = args.out / "eval" / (run if seed == 1000 else f"{run}_seed_{seed}") / task / "eval_info.json"
            if info.is_file():
                per_seed.append([int(s) for s in json.loads(info.read_text())["per_task"][0]["metrics"]["successes"]])
        if len(per_seed) == len(args.seeds):
            arm.setdefault(label, {})[task] = per_seed
args.file.write_text(json.dumps(arm) + "\n")
print({label: {task: [sum(e) * 100 // len(e) for e in seeds] for task, seeds in rows.items()} for label, rows in arm.items()})
