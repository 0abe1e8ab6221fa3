"""EMA A/B on the same checkpoints: lerobot-eval with the raw weights (--policy.extras.ema_decay=null)."""
import sys, json
from dataclasses import replace
from pathlib import Path
from idagc_bench import cli
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU, seed_row

train_out, out = Path(sys.argv[1]), Path(sys.argv[2])
size = replace(CPU, train_threads=1)
runner = Runner(out)
for seed in [int(s) for s in sys.argv[3].split(",")]:
    row = seed_row("IDAGC", seed)
    ckpt = train_out / "train" / cli.slug(row) / "checkpoints" / "last" / "pretrained_model"
    res = cli.stage_eval(runner, size, out, ckpt, f"IDAGC raw weights (seed {seed})", "cpu", ("--policy.extras.ema_decay=null",))
    print("RESULT", seed, json.dumps({t: {k: v for k, v in r.items() if k != "episode_successes"} for t, r in res.items()}), flush=True)
