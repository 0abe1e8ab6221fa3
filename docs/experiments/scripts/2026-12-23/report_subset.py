"""idagc-report with a subset of the CPU size's methods, so two subsets run side by side on one recording.

    python report_subset.py IDAGC,ACT all  --size cpu --kept-runs DIR --out OUT --report-dir R  # every stage
    python report_subset.py BAKU only --size cpu --kept-runs DIR --out OUT2   # train + eval, one run at a time

Why: the report trains IDAGC's seed-1000 run last; this starts it at once. `only` stops after train +
eval (its runs are kept in DIR), so the full report command later takes them back and writes results.json.
OUT2 needs OUT's recording (`ln -s OUT/data OUT2/data`).
"""
import sys
from dataclasses import replace
from pathlib import Path

from idagc_bench import cli
from idagc_bench.runner import Runner

methods, mode, argv = tuple(sys.argv[1].split(",")), sys.argv[2], sys.argv[3:]
cli.SIZES["cpu"] = replace(cli.SIZES["cpu"], methods=methods, parallel_runs=1 if mode == "only" else 2)
if mode != "only":
    sys.exit(cli.main(argv))
size, out, kept = cli.SIZES["cpu"], Path(argv[argv.index("--out") + 1]), Path(argv[argv.index("--kept-runs") + 1])
runner = Runner(out)
root = cli.stage_record(runner, size, out)
cli.stage_methods(runner, size, out, root, cli.stage_split(runner, size, out, root), "cpu", kept)
