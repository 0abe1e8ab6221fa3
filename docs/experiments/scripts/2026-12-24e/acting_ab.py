"""WritingAssist (and its held-out letter) evaluated again on trained IDAGC checkpoints with other acting flags:
the same checkpoints and env seeds as their first evaluation, so only how the policy acts changes.

    python acting_ab.py TRAINED_OUT OUT NAME [--policy.FLAG=VALUE ...]

TRAINED_OUT holds train/idagc, train/idagc_seed_1001, train/idagc_seed_1002 (an A/B arm's OUT).
"""
import json
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from idagc_bench import cli
from idagc_bench.results import bootstrap_interval
from idagc_bench.runner import Runner
from idagc_bench.sizes import CPU, WRITING, seed_row, slug

trained, out, name, flags = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3], tuple(sys.argv[4:])
runner = Runner(out)
seeds = CPU.train_seeds
checkpoints = {s: trained / "train" / slug(seed_row("IDAGC", s)) / "checkpoints" / "last" / "pretrained_model"
               for s in seeds}
rows: dict = {}
for row_name, letter in ((name, False), (f"{name}, held-out letter", True)):
    def evaluate(seed, row_name=row_name, letter=letter):
        env_flags = (f"--env.letters={CPU.held_out_letter}",) if letter else ()
        return cli.stage_eval(runner, CPU, out, checkpoints[seed], seed_row(row_name, seed), "cpu",
                              policy_flags=flags, tasks=(WRITING,), env_flags=env_flags)[WRITING]
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(evaluate, seeds))
    for seed, result in zip(seeds, results):
        rows.setdefault(seed_row(row_name, seed), {})[WRITING] = result
    print(row_name, [r["success"] for r in results],
          bootstrap_interval([r["episode_successes"] for r in results]), flush=True)
    (out / "acting_ab.json").write_text(json.dumps({"flags": flags, "rows": rows}, indent=1))
