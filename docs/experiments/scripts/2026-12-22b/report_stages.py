"""The CPU report's intent, pHRI and curve stages, run ahead of the report in its own work directory, on its IDAGC
seed-1000 checkpoint: the report (`idagc-report --size cpu --out OUT`, running in the background on the
training and evaluation stages) later finds intent.json, phri.json and the curve's evaluations and keeps them.

    python report_stages.py OUT [intent] [phri] [curve]
"""
import json
import sys
from pathlib import Path

import torch

from idagc_bench import cli
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU

torch.set_num_threads(1)
out, stages = Path(sys.argv[1]), sys.argv[2:] or ["intent", "phri"]
runner, root = Runner(out), out / "data"
split = json.loads((out / "split.json").read_text())
checkpoint = out / "train" / "idagc" / "checkpoints" / "last" / "pretrained_model"
if "intent" in stages:
    cli.stage_intent(runner, CPU, out, root, split, checkpoint, "cpu")
    print("intent.json written", flush=True)
if "phri" in stages:
    cli.stage_phri(runner, CPU, out, checkpoint, "cpu")
    print("phri.json written", flush=True)
if "curve" in stages:
    for point in cli.stage_curve(runner, CPU, out, checkpoint, "cpu"):
        print(point, flush=True)
