"""Speed of the scripted LIBERO recording (`python -m idagc_bench.libero record`), one render process against
one per core, side by side in one run on the same episodes: physics seconds, replay (render and write) seconds,
frames/s, and the replay's speed-up. Runs in the optional LIBERO venv; prints a JSON object, then a table.

    .venv-libero/bin/python benchmarks/libero_record_speed.py [--task libero_90:46] [--episodes 4] [--image-size 64]
"""

import argparse
import json
import os
import tempfile
from dataclasses import asdict
from pathlib import Path

for key, value in (("MUJOCO_GL", "egl"), ("HF_HUB_OFFLINE", "1"), ("OMP_NUM_THREADS", "1")):
    os.environ.setdefault(key, value)

from idagc_bench.libero.record import default_render_workers, record  # noqa: E402
from idagc_bench.libero.sim import TaskRef  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", default="libero_90:46")
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--image-size", type=int, default=64)
    args = parser.parse_args()
    runs = {}
    with tempfile.TemporaryDirectory() as scratch:
        for workers in sorted({1, default_render_workers()}):
            summary = record([TaskRef.parse(args.task)], args.episodes, Path(scratch) / f"w{workers}",
                             "local/bench", args.image_size, render_workers=workers)
            runs[workers] = {**asdict(summary), "frames_per_s": summary.frames / summary.render_seconds}
    one, most = runs[1], runs[max(runs)]
    results = {"task": args.task, "episodes": args.episodes, "image_size": args.image_size, "runs": runs,
               "replay_speedup": one["render_seconds"] / most["render_seconds"]}
    print(json.dumps(results, indent=2))
    print(f"\n{args.task}, {args.image_size} px, {args.episodes} episodes")
    print(f"{'render workers':<16}{'physics s':>10}{'replay s':>10}{'frames/s':>10}")
    for workers, run in runs.items():
        print(f"{workers:<16}{run['physics_seconds']:>10.1f}{run['render_seconds']:>10.1f}{run['frames_per_s']:>10.1f}")
    print(f"replay speed-up, {max(runs)} workers over 1: {results['replay_speedup']:.2f}")


if __name__ == "__main__":
    main()
