"""Issue 23: how much the scripted human's plan tells about its future, before any learned predictor: the
privileged oracle against constant velocity on the CPU report's recording and split (1 s horizon)."""
import json, sys
from pathlib import Path
from idagc_bench.baselines import ConstantVelocityBaseline
from idagc_bench.baselines.oracle import ORACLE_NAME, PlanOracle
from idagc_bench.intent_data import load_intent_set
from idagc_bench.intent_eval import evaluate

out = Path(sys.argv[1])
split = json.loads((out / "split.json").read_text())
data = load_intent_set(out / "data")
train = data.of_episodes(split["train_episodes"])
scored = data.of_episodes(split["test_episodes"] + split["held_out_episodes"])
predictors = {ORACLE_NAME: PlanOracle(), "constant_velocity": ConstantVelocityBaseline()}
rows = evaluate(predictors, train, scored, split["held_out_profile"])
print("oracle kept:", predictors[ORACLE_NAME].describe())
for r in rows:
    print(json.dumps({k: (round(v, 2) if isinstance(v, float) else v) for k, v in r.items()
                      if k in ("method", "slice", "frames", "e_avg_mm", "ade_1s_mm", "fde_1s_mm", "ade_0.1s_mm")}))
