"""WritingAssist alone at the quick size: record, train IDAGC with one lerobot-train seed, evaluate 20 episodes;
prints success and the share of episodes that got the marker out of its holder (the first of its four stages).

    python writing_scene.py OUT SEED [--steps=N] [EXTRA_TRAIN_FLAG ...]
    # OUT/data: a recording made by a first call (later calls may link it); the scene is the simulator the
    # interpreter imports (PYTHONPATH=<old checkout>/envs for the scene before the change)
"""
import json
import sys
from dataclasses import replace
from pathlib import Path

import lerobot_env_ur5hrc
from idagc_bench import cli
from idagc_bench.runner import Runner
from idagc_bench.sizes import METHODS, QUICK, SETTLE_STEPS, WRITING, slug
from lerobot_env_ur5hrc.tasks.writing_assist import WritingAssist

out, seed = Path(sys.argv[1]), int(sys.argv[2])
steps = [int(a.split("=", 1)[1]) for a in sys.argv[3:] if a.startswith("--steps=")]
extra_flags = [a for a in sys.argv[3:] if not a.startswith("--steps=")]
METHODS["IDAGC"] = [*METHODS["IDAGC"], *extra_flags]  # e.g. --dataset.image_transforms.enable=true
size = replace(QUICK, tasks=(WRITING,), episodes_per_task=60, eval_episodes=20, settle_steps=SETTLE_STEPS,
               train_threads=1, parallel_evals=1, train_steps=steps[-1] if steps else QUICK.train_steps,
               curve_checkpoints=3 if steps else 1)  # a longer run keeps its thirds, to evaluate them too
runner = Runner(out)
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)
checkpoint = cli.stage_train(runner, size, out, root, "IDAGC", "cpu", split["train_episodes"], seed)
method = f"IDAGC seed {seed}"
results = cli.stage_eval(runner, size, out, checkpoint, method, "cpu")
info = json.loads((out / "eval" / slug(method) / WRITING / "eval_info.json").read_text())
max_rewards = info["per_task"][0]["metrics"]["max_rewards"]
first_stage = 1 / len(WritingAssist.stages)  # the env's reward is the share of stages reached
grasped = 100.0 * sum(r >= first_stage for r in max_rewards) / len(max_rewards)
print("RESULT", lerobot_env_ur5hrc.__file__, seed, size.train_steps, extra_flags, json.dumps(
    {"success": results[WRITING]["success"], "progress": results[WRITING]["progress"], "marker_out": grasped}),
    flush=True)
