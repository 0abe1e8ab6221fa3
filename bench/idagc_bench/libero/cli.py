"""`python -m idagc_bench.libero` (in .venv-libero): screen which LIBERO tasks the scripted controller solves,
record a LeRobotDataset of scripted demonstrations, or print/run the Table I analog's plan.

    python -m idagc_bench.libero screen --suite libero_90 --episodes 10 --out screen_90.json
    python -m idagc_bench.libero record --tasks libero_90:46,libero_90:49 --episodes 30 --root data/libero_scripted
    python -m idagc_bench.libero table1 --screen screen_90.json screen_10.json --out runs/libero_table1 --plan
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import asdict
from pathlib import Path


def _tasks(text: str):
    from .sim import TaskRef

    return [TaskRef.parse(t.strip()) for t in text.split(",") if t.strip()]


def _screen(args) -> int:
    from .record import screen_task
    from .sim import TaskRef, suite

    refs = _tasks(args.tasks) if args.tasks else [TaskRef(args.suite, i) for i in range(len(suite(args.suite).tasks))]
    out = Path(args.out) if args.out else None
    done = {}
    if out and out.exists():  # resume: keep the tasks already screened
        done = {r["task"]: r for r in json.loads(out.read_text())["results"]}
    results = list(done.values())
    for ref in refs:
        if str(ref) in done:
            continue
        result = screen_task(ref, args.episodes, args.first_init_state, stop_after_failures=args.stop_after_failures)
        row = {**asdict(result), "rate": result.rate}
        results.append(row)
        status = result.error or f"{result.successes}/{result.episodes}"
        print(f"{ref}  {status:>6}  {result.seconds:6.1f} s  {result.language}", flush=True)
        if out:
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(json.dumps({"episodes": args.episodes, "first_init_state": args.first_init_state,
                                       "stop_after_failures": args.stop_after_failures, "results": results},
                                      indent=1))
    solved = [r for r in results if r["episodes"] == args.episodes and r["rate"] >= args.min_rate]
    print(f"solved in >= {args.min_rate:.0%} of {args.episodes} episodes: "
          + (",".join(r["task"] for r in solved) or "none"))
    return 0


def _record(args) -> int:
    from .record import default_render_workers, record

    workers = default_render_workers() if args.render_workers is None else args.render_workers
    if workers < 1:
        raise SystemExit(f"--render-workers must be at least 1, got {workers}")
    summary = record(_tasks(args.tasks), args.episodes, Path(args.root), args.repo_id, args.image_size,
                     video=not args.no_video, first_init_state=args.first_init_state, render_workers=workers)
    print(json.dumps(asdict(summary), indent=1))
    return 0


def _table1(args) -> int:
    from .table1 import main as table1_main

    return table1_main(args)


def main(argv: list[str] | None = None) -> int:
    # Before MuJoCo is imported: headless EGL rendering, offline, one thread (as the tests run).
    for key, value in (("MUJOCO_GL", "egl"), ("HF_HUB_OFFLINE", "1"), ("OMP_NUM_THREADS", "1")):
        os.environ.setdefault(key, value)
    from . import sim  # noqa: F401  (an ImportError names the install)

    parser = argparse.ArgumentParser(prog="python -m idagc_bench.libero", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    s = sub.add_parser("screen", help="run the scripted controller, physics only, and count successes per task")
    s.add_argument("--suite", default="libero_90")
    s.add_argument("--tasks", help="SUITE:ID,... (default: every task of --suite)")
    s.add_argument("--episodes", type=int, default=10)
    s.add_argument("--first-init-state", type=int, default=0)
    s.add_argument("--stop-after-failures", type=int, default=2,
                   help="stop a task after this many failures (2: it can no longer reach 9 of 10)")
    s.add_argument("--min-rate", type=float, default=0.9)
    s.add_argument("--out", help="results JSON (resumed if it exists)")
    s.set_defaults(func=_screen)
    r = sub.add_parser("record", help="scripted demonstrations into a LeRobotDataset (physics, then a render replay)")
    r.add_argument("--tasks", required=True)
    r.add_argument("--episodes", type=int, required=True, help="successful episodes per task")
    r.add_argument("--root", required=True)
    r.add_argument("--repo-id", default="local/libero_scripted")
    r.add_argument("--image-size", type=int, default=128)
    r.add_argument("--no-video", action="store_true", help="PNG frames instead of video")
    r.add_argument("--render-workers", type=int, default=None,
                   help="processes that render the replay (default: one per core)")
    r.add_argument("--first-init-state", type=int, default=20,
                   help="episode k starts from init state first+k; lerobot-eval uses 0, 1, ...")
    r.set_defaults(func=_record)
    t = sub.add_parser("table1", help="the Table I analog: record, train IDAGC and BAKU per seed, lerobot-eval")
    from .table1 import add_arguments

    add_arguments(t)
    t.set_defaults(func=_table1)
    args = parser.parse_args(argv)
    start = time.perf_counter()
    rc = args.func(args)
    print(f"took {time.perf_counter() - start:.0f} s", file=sys.stderr)
    return rc
