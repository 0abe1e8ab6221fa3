"""The A/B table: success % per task, per seed, mean and 95 % interval (bootstrap over seeds, then episodes)."""
import json, sys
from pathlib import Path
import numpy as np
from idagc_bench.results import bootstrap_interval

TASKS = ("PHRIObstacle-v0", "RemoteHandover-v0", "GuidedPlace-v0")

def read(eval_dir: Path):
    out = {}
    for t in TASKS:
        p = eval_dir / t / "eval_info.json"
        if p.is_file():
            info = json.loads(p.read_text())
            out[t] = [int(s) for pt in info["per_task"] for s in pt["metrics"]["successes"]]
    return out

def counts(pct, n=50):
    k = int(round(pct * n / 100)); return [1] * k + [0] * (n - k)

rows = json.loads(Path(sys.argv[1]).read_text())  # {row: {seed: path or [pct, pct, pct]}}
for name, seeds in rows.items():
    per_task = {t: [] for t in TASKS}
    labels = []
    for seed, src in seeds.items():
        labels.append(seed)
        data = read(Path(src)) if isinstance(src, str) else {t: counts(v) for t, v in zip(TASKS, src)}
        for t in TASKS:
            per_task[t].append(data.get(t))
    cells = []
    for t in TASKS:
        got = [e for e in per_task[t] if e is not None]
        if not got:
            cells.append("-"); continue
        mean = np.mean([np.mean(e) for e in got]) * 100
        lo, hi = bootstrap_interval(got)
        cells.append(f"{mean:.0f} [{lo:.0f}, {hi:.0f}] ({' / '.join(f'{np.mean(e)*100:.0f}' for e in got)})")
    print(f"| {name} (seeds {', '.join(labels)}) | " + " | ".join(cells) + " |")
