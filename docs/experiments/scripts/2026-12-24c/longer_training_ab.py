"""The longer-training arm of an A/B at the CPU size (issue 25): arm A's three IDAGC runs (seeds 1000-1002,
4800 steps, the dart-finishes A/B, whose recording and split this reuses) continued to 9600 steps with
`lerobot-train --resume` (constant learning rate, so this is the 9600-step run), then evaluated through the
report's own stages, 50 episodes per task and seed, the held-out letter included.

    python longer_training_ab.py ARM_A_OUT OUT
"""
import json
import shutil
import sys
from dataclasses import replace
from pathlib import Path

from idagc_bench import cli
from idagc_bench.results import bootstrap_interval
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU, seed_row, slug

STEPS = 9600
arm_a, out = Path(sys.argv[1]), Path(sys.argv[2])
size = replace(CPU, methods=("IDAGC",), acting_ablations=False, parallel_runs=3, train_steps=STEPS)
out.mkdir(parents=True, exist_ok=True)
if not (out / "data").exists():
    shutil.copytree(arm_a / "data", out / "data", copy_function=lambda s, d: Path(d).hardlink_to(s))
    shutil.copy(arm_a / "split.json", out / "split.json")
for seed in size.train_seeds:
    name = slug(seed_row("IDAGC", seed))
    run = out / "train" / name
    if run.exists():
        continue
    last = arm_a / "train" / name / "checkpoints" / "004800"
    shutil.copytree(last, run / "checkpoints" / "004800")
    (run / "checkpoints" / "last").symlink_to("004800")
    config_path = run / "checkpoints" / "004800" / "pretrained_model" / "train_config.json"
    config = json.loads(config_path.read_text())
    config.update(steps=STEPS, output_dir=str(run))
    config["dataset"]["root"] = str(out / "data")
    config_path.write_text(json.dumps(config, indent=4))

runner = Runner(out)
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)
rows = cli.stage_methods(runner, size, out, root, split, "cpu").evaluations
for row_name in ("IDAGC", cli.HELD_OUT_LETTER_ROW):
    seeds = [seed_row(row_name, seed) for seed in size.train_seeds]
    for task in next(iter(rows[r] for r in seeds)):
        per_seed = [rows[r][task]["episode_successes"] for r in seeds]
        print(row_name, task, [rows[r][task]["success"] for r in seeds], bootstrap_interval(per_seed), flush=True)
(out / "longer_training_ab.json").write_text(json.dumps(rows, indent=1))
