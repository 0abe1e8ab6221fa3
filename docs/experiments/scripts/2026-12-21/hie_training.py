"""The policy's HIE trained jointly, pre-trained then joint, and alone, on one quick report's split.

    python hie_training.py REPORT_OUT NAME=CHECKPOINT [NAME=CHECKPOINT ...]

REPORT_OUT holds the recording (data/) and split.json; each CHECKPOINT is a pretrained_model folder trained on
that split. Prints e_avg (mm, over the 1 s horizon) per method on all test frames and in the second after an intent
change, with HIE alone (trained to convergence on the same train episodes) and constant velocity beside them.
"""
import json
import sys
from pathlib import Path

from idagc_bench.baselines.constant_velocity import ConstantVelocityBaseline
from idagc_bench.cli import REPO_ID
from idagc_bench.hie import HIEPredictor
from idagc_bench.hie_alone import HIEAlone
from idagc_bench.intent_data import load_intent_set
from idagc_bench.intent_eval import evaluate

out = Path(sys.argv[1])
split = json.loads((out / "split.json").read_text())
data = load_intent_set(out / "data")
train, test = data.of_episodes(split["train_episodes"]), data.of_episodes(split["test_episodes"])
predictors = {name: HIEPredictor(path, REPO_ID, out / "data") for name, path in (a.split("=", 1) for a in sys.argv[2:])}
predictors["HIE alone"] = HIEAlone(epochs=100, batch_size=64)
predictors["constant velocity"] = ConstantVelocityBaseline()
rows = evaluate(predictors, train, test)
table = {(r["method"], r["slice"]): r for r in rows}
print(f"{'method':<28}{'all e_avg mm':>14}{'after change mm':>17}{'minADE_20 mm':>14}")
for name in predictors:
    a, c = table[(name, "all")], table[(name, "after intent change")]
    print(f"{name:<28}{a['e_avg_mm']:>14.2f}{c['e_avg_mm']:>17.2f}{a.get('min_ade_1s_mm', float('nan')):>14.2f}")
print("epochs of HIE alone:", predictors["HIE alone"].epochs_run)
print(json.dumps(rows))
