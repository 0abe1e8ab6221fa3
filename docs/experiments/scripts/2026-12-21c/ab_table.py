"""Two arms of an A/B: per task each seed's success %, the mean with its 95 % interval (bootstrap over
seeds and episodes), and the interval of the difference B - A.

    python ab_table.py ARM_A ARM_B

An arm is a report's OUT folder (its lerobot-eval outputs), or a JSON file {row: {task: [[0/1 per episode]
per seed]}} with row "" for IDAGC and "held-out letter" (`--export OUT FILE [SEED ...]` writes one from an
OUT folder, of training seeds 1000, 1001, 1002 or those given, so an arm outlives the machine its checkpoints
were on).
"""
import json
import sys
from pathlib import Path

import numpy as np

from idagc_bench.results import bootstrap_interval, bootstrap_means

TASKS = ("PHRIObstacle-v0", "RemoteHandover-v0", "GuidedPlace-v0", "WritingAssist-v0")
SEEDS = (1000, 1001, 1002)
ROWS = {"": "idagc", "held-out letter": "idagc_held_out_letter"}  # row -> the report's run name of seed 1000


def episodes(out: Path, run: str, seed: int, task: str) -> list[int] | None:
    info = out / "eval" / (run if seed == SEEDS[0] else f"{run}_seed_{seed}") / task / "eval_info.json"
    if not info.is_file():
        return None
    return [int(s) for s in json.loads(info.read_text())["per_task"][0]["metrics"]["successes"]]


def load_arm(path: Path, seeds: tuple[int, ...] = SEEDS) -> dict:
    """{row: {task: [episodes per seed]}}, only the tasks every seed of the row was evaluated on."""
    if path.is_file():
        return json.loads(path.read_text())
    arm = {}
    for label, run in ROWS.items():
        for task in TASKS:
            per_seed = [episodes(path, run, seed, task) for seed in seeds]
            if all(e is not None for e in per_seed):
                arm.setdefault(label, {})[task] = per_seed
    return arm


def difference_interval(a: list[np.ndarray], b: list[np.ndarray]) -> list[float]:
    """95 % interval (points) of B - A, the two arms resampled independently."""
    diffs = bootstrap_means([list(e) for e in b], seed=1) - bootstrap_means([list(e) for e in a], seed=0)
    return [float(x) for x in np.percentile(diffs, [2.5, 97.5]) * 100]


if sys.argv[1] == "--export":
    Path(sys.argv[3]).write_text(json.dumps(load_arm(Path(sys.argv[2]), tuple(map(int, sys.argv[4:])) or SEEDS)) + "\n")
    sys.exit(0)
arm_a, arm_b = (load_arm(Path(p)) for p in sys.argv[1:3])
print("| task | A seeds | A mean [95 %] | B seeds | B mean [95 %] | B - A [95 %] |\n|---|---|---|---|---|---|")
for label in ROWS:
    for task in TASKS:
        if task not in arm_a.get(label, {}) or task not in arm_b.get(label, {}):
            continue
        a, b = ([np.asarray(e) for e in arm[label][task]] for arm in (arm_a, arm_b))
        cells = []
        for arm in (a, b):
            low, high = bootstrap_interval([list(e) for e in arm])
            cells += [" / ".join(f"{100 * e.mean():.0f}" for e in arm),
                      f"{100 * np.mean([e.mean() for e in arm]):.1f} [{low:.1f}, {high:.1f}]"]
        low, high = difference_interval(a, b)
        diff = 100 * (np.mean([e.mean() for e in b]) - np.mean([e.mean() for e in a]))
        print(f"| {task.removesuffix('-v0')}{', ' + label if label else ''} | {' | '.join(cells)} | "
              f"{diff:+.1f} [{low:+.1f}, {high:+.1f}] |")
