"""Quick-size variant lane: record (shared dir), split, train IDAGC, evaluate; prints RESULT."""
import sys, json, time
from dataclasses import replace
from pathlib import Path
from idagc_bench import cli
from idagc_bench.runner import Runner
from idagc_bench.sizes import QUICK

out = Path(sys.argv[1]); change = json.loads(sys.argv[2]); extra = json.loads(sys.argv[3]) if len(sys.argv) > 3 else {}
overrides = {"idagc": {**QUICK.overrides["idagc"], **extra}}
size = replace(QUICK, overrides=overrides, **change)
runner = Runner(out)
t0 = time.time()
root = cli.stage_record(runner, size, out); t1 = time.time()
split = cli.stage_split(runner, size, out, root)
ckpt = cli.stage_train(runner, size, out, root, "IDAGC", "cpu", split["train_episodes"]); t2 = time.time()
res = cli.stage_eval(runner, size, out, ckpt, "IDAGC", "cpu"); t3 = time.time()
print("TIMES record %.0f train %.0f eval %.0f" % (t1 - t0, t2 - t1, t3 - t2))
print("RESULT", json.dumps({t: r["success"] for t, r in res.items()}), flush=True)
