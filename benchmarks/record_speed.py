"""Recording and loading speed of `ur5hrc-record` datasets.

Measures, on the real simulator and expert: the simulator alone (rollouts, no writing), writing those
rollouts alone (PNG images), recording with AV1 video and with PNG images (episodes/min, frames/s,
everything included; the recorder simulates in a worker process while it writes), and LeRobot's
`__getitem__` time per item on each recording (no delta_timestamps: the 100 Hz history is already inside
each frame; goal <= 3 ms). "serial / pipelined" is (simulator alone + writing alone) over the PNG
recording's time: what simulating beside the writer saves. Prints a JSON object, then a table.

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

from lerobot_env_ur5hrc.recording.features import (DATASET_FPS, FUTURE_LENGTH, ROBOT_TYPE, SENSOR_RATE_HZ,
                                                   dataset_features)
from lerobot_env_ur5hrc.recording.image_embedding import batched_image_embedding
from lerobot_env_ur5hrc.recording.labels import sample_stride
from lerobot_env_ur5hrc.recording.record import RecordConfig, record, write_episode
from lerobot_env_ur5hrc.recording.rollout import Episode, run_episode
from lerobot_env_ur5hrc.recording.simulators import SimulatorPool


def simulator_only(task: str, episodes: int, image_size: int, seed: int) -> tuple[dict, list[Episode], int]:
    """The rollouts' timing, the rollouts, and the env's T_obs."""
    simulators = SimulatorPool(image_size)
    env, expert = simulators.get(task, "nominal")
    rollouts, start = [], time.perf_counter()
    for attempt in tqdm(range(episodes), desc="simulator only", unit="episode"):
        rollouts.append(run_episode(env, expert, seed=seed + attempt))
    seconds = time.perf_counter() - start
    t_obs = env.observation_space["human"].shape[0]
    simulators.close()
    return {"episodes": episodes, "frames": sum(len(r.frames) for r in rollouts), "seconds": seconds}, rollouts, t_obs


def writing_only(rollouts: list[Episode], t_obs: int, image_size: int, root: Path) -> dict:
    """The recorder's writing of finished rollouts into a PNG dataset, as it writes them."""
    start = time.perf_counter()
    with batched_image_embedding():
        dataset = LeRobotDataset.create("local/bench", DATASET_FPS, dataset_features(t_obs, image_size, False),
                                        root=root, robot_type=ROBOT_TYPE, use_videos=False)
        for rollout in tqdm(rollouts, desc="writing only", unit="episode"):
            write_episode(dataset, rollout, sample_stride(DATASET_FPS, SENSOR_RATE_HZ), FUTURE_LENGTH)
        dataset.finalize()
    return {"episodes": len(rollouts), "frames": sum(len(r.frames) for r in rollouts),
            "seconds": time.perf_counter() - start}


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
    simulated, rollouts, t_obs = simulator_only(args.task, args.episodes, args.image_size, args.seed)
    results["simulator_only"] = with_rates(simulated)
    with tempfile.TemporaryDirectory() as scratch:
        results["writing_only"] = with_rates(writing_only(rollouts, t_obs, args.image_size, Path(scratch) / "written"))
        for video in (True, False):
            name = "video" if video else "no_video"
            root = Path(scratch) / name
            run = with_rates(recording(args.task, args.episodes, args.image_size, args.seed, video, root))
            run["getitem_ms"] = getitem_ms(root, args.items, args.seed)
            results[name] = run
    serial_s = results["simulator_only"]["seconds"] + results["writing_only"]["seconds"]
    results["serial_over_pipelined"] = serial_s / results["no_video"]["seconds"]
    print(json.dumps(results, indent=2))
    print(f"\n{args.task}, {args.image_size} px, {args.episodes} episodes")
    print(f"{'run':<16}{'episodes/min':>14}{'frames/s':>10}{'getitem ms':>12}")
    for name in ("simulator_only", "writing_only", "video", "no_video"):
        run = results[name]
        getitem = f"{run['getitem_ms']:.2f}" if "getitem_ms" in run else "-"
        print(f"{name:<16}{run['episodes_per_min']:>14.1f}{run['frames_per_s']:>10.1f}{getitem:>12}")
    print(f"serial / pipelined (PNG): {results['serial_over_pipelined']:.2f}")


if __name__ == "__main__":
    main()
