"""A/B lane: record (shared), split, then train + evaluate IDAGC with the given seeds, through the report's stages."""
import sys, json
from dataclasses import replace
from pathlib import Path
from idagc_bench import cli
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU, seed_row

out = Path(sys.argv[1]); seeds = [int(s) for s in sys.argv[2].split(",")]
size = replace(CPU, train_threads=1)
runner = Runner(out)
root = cli.stage_record(runner, size, out)
split = cli.stage_split(runner, size, out, root)
for seed in seeds:
    ckpt = cli.stage_train(runner, size, out, root, "IDAGC", "cpu", split["train_episodes"], seed)
    res = cli.stage_eval(runner, size, out, ckpt, seed_row("IDAGC", seed), "cpu")
    print("RESULT", seed, json.dumps(res), flush=True)
