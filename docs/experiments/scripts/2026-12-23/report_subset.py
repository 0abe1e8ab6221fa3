"""idagc-report with a subset of a size's methods, so two subsets run side by side on one recording.

    python report_subset.py IDAGC,ACT all  --size cpu --kept-runs DIR --out OUT --report-dir R  # every stage
    python report_subset.py BAKU only --size cpu --kept-runs DIR --out OUT2   # train + eval, one run at a time

Why: the report trains IDAGC's seed-1000 run last; this starts it at once. `only` stops after train +
eval (its runs are kept in DIR), so the full report command later takes them back and writes results.json.
OUT2 needs OUT's recording (`ln -s OUT/data OUT2/data`).
"""
import sys
from dataclasses import replace

from idagc_bench import cli
from idagc_bench.runner import Runner

methods, mode, argv = tuple(sys.argv[1].split(",")), sys.argv[2], sys.argv[3:]
args = cli.build_parser().parse_args(argv)
size = cli.SIZES[args.size]
cli.SIZES[args.size] = size = replace(size, methods=methods, parallel_runs=1 if mode == "only" else size.parallel_runs)
if mode != "only":
    sys.exit(cli.main(argv))
runner = Runner(args.out)
root = cli.stage_record(runner, size, args.out)
cli.stage_methods(runner, size, args.out, root, cli.stage_split(runner, size, args.out, root), args.device,
                  args.kept_runs)
