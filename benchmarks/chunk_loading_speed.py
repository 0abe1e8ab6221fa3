"""Training-sample load time with IDAGC's action chunks: LeRobot's reader vs the plugin's column-only query.

Records a small PNG dataset with the real simulator and expert (or reads --root), then loads the same random
samples with `delta_timestamps` from IDAGCConfig (an action chunk of chunk_size + 1 rows) with LeRobot
0.6.1's `_query_hf_dataset`, with `lerobot_compat.query_columns_only` (the column selected once per dataset,
as training reads), and with the column selected again for every sample (its first version), alternating to
share the machine's noise. Prints a JSON object, then a table.

    python benchmarks/chunk_loading_speed.py [--episodes 4] [--image-size 64] [--items 200] [--root DIR]
"""

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np
from lerobot.datasets.factory import resolve_delta_timestamps
from lerobot.datasets.lerobot_dataset import LeRobotDataset

from lerobot_env_ur5hrc.recording.record import RecordConfig, record
from lerobot.datasets.dataset_reader import DatasetReader

from lerobot_policy_idagc import IDAGCConfig, lerobot_compat

ORIGINAL_QUERY = DatasetReader._query_hf_dataset


def columns_selected_per_sample(reader, query_indices):
    reader.__dict__.pop("_idagc_columns", None)
    return lerobot_compat.query_columns_only(reader, query_indices)


QUERIES = {"lerobot": ORIGINAL_QUERY, "columns_per_sample": columns_selected_per_sample,
           "columns_only": lerobot_compat.query_columns_only}


def sample_ms(dataset: LeRobotDataset, indices: np.ndarray, query) -> float:
    DatasetReader._query_hf_dataset = query
    start = time.perf_counter()
    for index in indices:
        dataset[int(index)]
    return 1000 * (time.perf_counter() - start) / len(indices)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--image-size", type=int, default=64)
    parser.add_argument("--items", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--root", type=Path, help="an existing dataset (repo id local/ur5hrc) instead of recording")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as scratch:
        root, repo_id = args.root, "local/ur5hrc"
        if root is None:
            root, repo_id = Path(scratch) / "bench", "local/bench"
            record(RecordConfig(tasks=["RemoteHandover-v0"], episodes=args.episodes, root=root, repo_id=repo_id,
                                image_size=args.image_size, seed=args.seed, video=False))
        meta = LeRobotDataset(repo_id, root=root).meta
        dataset = LeRobotDataset(repo_id, root=root, delta_timestamps=resolve_delta_timestamps(IDAGCConfig(), meta))
        indices = np.random.default_rng(args.seed).integers(len(dataset), size=args.items)
        dataset[int(indices[0])]  # the first access opens the files
        times = {name: [] for name in QUERIES}
        for _ in range(args.rounds):
            for name, query in QUERIES.items():
                times[name].append(sample_ms(dataset, indices, query))
        DatasetReader._query_hf_dataset = ORIGINAL_QUERY

    results = {
        "frames": meta.total_frames, "cameras": len(meta.camera_keys), "image_size": meta.shapes[meta.camera_keys[0]],
        "action_rows_per_sample": len(IDAGCConfig().action_delta_indices), "items": args.items, "rounds": args.rounds,
        **{f"{name}_ms_per_sample": float(np.median(values)) for name, values in times.items()},
    }
    results["speedup"] = results["lerobot_ms_per_sample"] / results["columns_only_ms_per_sample"]
    results["speedup_over_per_sample_select"] = (results["columns_per_sample_ms_per_sample"]
                                                 / results["columns_only_ms_per_sample"])
    print(json.dumps(results, indent=2))
    print(f"\n{'query':<20}{'ms/sample (median of rounds)':>30}")
    for name in QUERIES:
        print(f"{name:<20}{results[f'{name}_ms_per_sample']:>30.2f}")
    print(f"speedup {results['speedup']:.2f}x")


if __name__ == "__main__":
    main()
