"""WritingAssist in closed loop, the report's writing stage for IDAGC checkpoints only (ACT and BAKU not yet
trained): success, writing-phase pHRI, tracking error and mode-switch latency per method, the pHRI
controllers and the privileged expert on the same episodes, and IDAGC on the held-out letter.

    python writing_phase.py OUT.json SEEDS_PER_PROFILE ROW=CHECKPOINT [ROW=CHECKPOINT ...]
"""
import json
import sys

import torch

from idagc_bench.sizes import CPU
from idagc_bench.writing_eval import run_writing_comparison

torch.set_num_threads(1)
out, per_profile = sys.argv[1], int(sys.argv[2])
checkpoints = dict(arg.split("=", 1) for arg in sys.argv[3:])
seeds = list(range(CPU.eval_seed, CPU.eval_seed + per_profile))
result = run_writing_comparison(checkpoints, seeds, CPU.phri_profiles, held_out_letter=CPU.held_out_letter,
                                held_out_methods=tuple(checkpoints))
with open(out, "w") as f:
    json.dump(result, f)
for row in result["rows"]:
    if row["profile"] == "all":
        print({k: v for k, v in row.items() if not isinstance(v, list)}, flush=True)
