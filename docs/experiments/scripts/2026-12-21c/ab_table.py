"""Two arms of an A/B from their lerobot-eval outputs: per task each seed's success %, the mean with its
95 % interval (bootstrap over seeds and episodes), and the interval of the difference B - A.

    python ab_table.py OUT_A OUT_B
"""
import json
import sys
from pathlib import Path

import numpy as np

from idagc_bench.results import bootstrap_interval, bootstrap_means

TASKS = ("PHRIObstacle-v0", "RemoteHandover-v0", "GuidedPlace-v0", "WritingAssist-v0")
ROWS = {"": ("idagc", "idagc_seed_1001", "idagc_seed_1002"),
        "held-out letter": ("idagc_held_out_letter", "idagc_held_out_letter_seed_1001", "idagc_held_out_letter_seed_1002")}


def episodes(out: Path, run: str, task: str) -> list[float] | None:
    info = out / "eval" / run / task / "eval_info.json"
    if not info.is_file():
        return None
    return [float(s) for s in json.loads(info.read_text())["per_task"][0]["metrics"]["successes"]]


def difference_interval(a: list[np.ndarray], b: list[np.ndarray]) -> list[float]:
    """95 % interval (points) of B - A, the two arms resampled independently."""
    diffs = bootstrap_means([list(e) for e in b], seed=1) - bootstrap_means([list(e) for e in a], seed=0)
    return [float(x) for x in np.percentile(diffs, [2.5, 97.5]) * 100]


out_a, out_b = Path(sys.argv[1]), Path(sys.argv[2])
print("| task | A seeds | A mean [95 %] | B seeds | B mean [95 %] | B - A [95 %] |\n|---|---|---|---|---|---|")
for label, runs in ROWS.items():
    for task in TASKS:
        arms = [[episodes(out, run, task) for run in runs] for out in (out_a, out_b)]
        if any(e is None for arm in arms for e in arm):
            continue
        a, b = ([np.asarray(e) for e in arm] for arm in arms)
        cells = []
        for arm in (a, b):
            low, high = bootstrap_interval([list(e) for e in arm])
            cells += [" / ".join(f"{100 * e.mean():.0f}" for e in arm),
                      f"{100 * np.mean([e.mean() for e in arm]):.1f} [{low:.1f}, {high:.1f}]"]
        low, high = difference_interval(a, b)
        diff = 100 * (np.mean([e.mean() for e in b]) - np.mean([e.mean() for e in a]))
        print(f"| {task.removesuffix('-v0')}{', ' + label if label else ''} | {' | '.join(cells)} | "
              f"{diff:+.1f} [{low:+.1f}, {high:+.1f}] |")
