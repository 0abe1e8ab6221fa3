"""Recording and loading speed of `ur5hrc-record` datasets.

Measures, on the real simulator and expert: the simulator alone (rollouts, no writing), recording with AV1
video and with PNG images (episodes/min, frames/s, everything included), and LeRobot's `__getitem__` time per
item on each recording (no delta_timestamps: the 100 Hz history is already inside each frame; goal <= 3 ms).
Prints a JSON object, then a table.

    python benchmarks/record_speed.py [--task RemoteHandover-v0] [--episodes 3] [--image-size 128] [--items 300]
"""

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np
from lerobot.datasets.lerobot_dataset import LeRobotDataset
from tqdm import tqdm

from lerobot_env_ur5hrc.recording.record import RecordConfig, record
from lerobot_env_ur5hrc.recording.rollout import run_episode
from lerobot_env_ur5hrc.recording.simulators import SimulatorPool


def simulator_only(task: str, episodes: int, image_size: int, seed: int) -> dict:
    simulators = SimulatorPool(image_size)
    env, expert = simulators.get(task, "nominal")
    frames, start = 0, time.perf_counter()
    for attempt in tqdm(range(episodes), desc="simulator only", unit="episode"):
        frames += len(run_episode(env, expert, seed=seed + attempt).frames)
    seconds = time.perf_counter() - start
    simulators.close()
    return {"episodes": episodes, "frames": frames, "seconds": seconds}


def recording(task: str, episodes: int, image_size: int, seed: int, video: bool, root: Path) -> dict:
    config = RecordConfig(
        tasks=[task], episodes=episodes, root=root, repo_id="local/bench", image_size=image_size,
        seed=seed, video=video, keep_failed=True,
    )
    start = time.perf_counter()
    summary = record(config)
    seconds = time.perf_counter() - start  # includes env creation, finalize and the card
    return {"episodes": summary.kept, "frames": summary.frames, "seconds": seconds}


def getitem_ms(root: Path, items: int, seed: int) -> float:
    dataset = LeRobotDataset("local/bench", root=root)
    indices = np.random.default_rng(seed).integers(len(dataset), size=items)
    dataset[int(indices[0])]  # the first access opens files and decoders
    start = time.perf_counter()
    for index in indices:
        dataset[int(index)]
    return 1000 * (time.perf_counter() - start) / items


def with_rates(run: dict) -> dict:
    return {
        **run,
        "episodes_per_min": 60 * run["episodes"] / run["seconds"],
        "frames_per_s": run["frames"] / run["seconds"],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", default="RemoteHandover-v0")
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--image-size", type=int, default=128)
    parser.add_argument("--items", type=int, default=300)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    results = {"task": args.task, "image_size": args.image_size}
    results["simulator_only"] = with_rates(simulator_only(args.task, args.episodes, args.image_size, args.seed))
    with tempfile.TemporaryDirectory() as scratch:
        for video in (True, False):
            name = "video" if video else "no_video"
            root = Path(scratch) / name
            run = with_rates(recording(args.task, args.episodes, args.image_size, args.seed, video, root))
            run["getitem_ms"] = getitem_ms(root, args.items, args.seed)
            results[name] = run
    print(json.dumps(results, indent=2))
    print(f"\n{args.task}, {args.image_size} px, {args.episodes} episodes")
    print(f"{'run':<16}{'episodes/min':>14}{'frames/s':>10}{'getitem ms':>12}")
    for name in ("simulator_only", "video", "no_video"):
        run = results[name]
        getitem = f"{run['getitem_ms']:.2f}" if "getitem_ms" in run else "-"
        print(f"{name:<16}{run['episodes_per_min']:>14.1f}{run['frames_per_s']:>10.1f}{getitem:>12}")


if __name__ == "__main__":
    main()
