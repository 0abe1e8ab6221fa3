"""`ur5hrc-annotate`: add the `intent.*` training labels to a recorded LeRobotDataset.

    ur5hrc-annotate --root DIR [--repo-id local/name] [--output-root OUT] [--mode 2]

The labels are computed from the dataset's own `observation.human` windows (labels.py), so any recording
with that history, a real UR5's included, can be annotated. `intent.mode` is recorded from the env and
kept; a dataset without it needs `--mode`, the one mode all of its episodes were recorded in.
Existing `intent.future*` columns are recomputed. Without `--output-root` the dataset is rewritten in place.
"""

import argparse
import shutil
import sys
from pathlib import Path

import numpy as np
from lerobot.datasets.compute_stats import aggregate_stats, compute_episode_stats
from lerobot.datasets.dataset_tools import modify_features
from lerobot.datasets.io_utils import write_stats
from lerobot.datasets.lerobot_dataset import LeRobotDataset
from tqdm import tqdm

from .features import FUTURE_KEY, FUTURE_LENGTH, FUTURE_MASK_KEY, MODE_KEY, MODE_NAMES, label_features
from .labels import future_labels, sample_stride
from .manifest import MANIFEST_PATH

HUMAN_KEY = "observation.human"


def sensor_rate_of(features: dict, override: int | None) -> int:
    """The history windows' sample rate: given, or as the recorder documented it in the feature's info."""
    rate = override or (features[HUMAN_KEY].get("info") or {}).get("rate_hz")
    if not rate:
        raise ValueError(f"{HUMAN_KEY} does not document its sample rate in meta/info.json: pass --sensor-rate-hz")
    return int(rate)


def episode_bounds(episode_index: np.ndarray) -> list[tuple[int, int]]:
    """(start, end) rows of each episode; LeRobot stores an episode's rows contiguously."""
    starts = np.flatnonzero(np.r_[True, episode_index[1:] != episode_index[:-1]])
    return list(zip(starts.tolist(), np.r_[starts[1:], len(episode_index)].tolist()))


def dataset_labels(dataset: LeRobotDataset, t_fut: int, sensor_rate_hz: int) -> tuple[dict, list]:
    """`intent.future` and `intent.future_mask` of every frame in the dataset's row order, and the episode rows."""
    stride = sample_stride(dataset.meta.fps, sensor_rate_hz)
    columns = dataset.hf_dataset.select_columns(["episode_index", "frame_index", HUMAN_KEY]).with_format("numpy")
    episode_index, frame_index = columns["episode_index"], columns["frame_index"]
    windows = np.asarray(columns[HUMAN_KEY], dtype=np.float32)
    future = np.empty((len(windows), t_fut, windows.shape[2]), dtype=np.float32)
    mask = np.empty((len(windows), t_fut), dtype=np.float32)
    bounds = episode_bounds(episode_index)
    for start, end in tqdm(bounds, desc="annotating episodes", unit="episode"):
        if not np.array_equal(frame_index[start:end], np.arange(end - start)):
            raise ValueError(f"episode {episode_index[start]} is not stored contiguously in frame order")
        future[start:end], mask[start:end] = future_labels(windows[start:end], t_fut, stride)
    return {FUTURE_KEY: future, FUTURE_MASK_KEY: mask}, bounds


def label_stats(labels: dict, bounds: list, features: dict) -> dict:
    """Per-episode stats aggregated as LeRobot does at record time (its `recompute_stats` fails on 2-D features)."""
    per_episode = [
        compute_episode_stats({key: values[start:end] for key, values in labels.items()}, features)
        for start, end in bounds
    ]
    return aggregate_stats(per_episode)


def _check_source(dataset: LeRobotDataset, mode: int | None) -> None:
    features = dataset.meta.features
    if HUMAN_KEY not in features or len(features[HUMAN_KEY]["shape"]) != 2:
        raise ValueError(f"{dataset.root} has no {HUMAN_KEY} history window of shape (T_obs, 6) to derive labels from")
    if mode is not None and mode not in MODE_NAMES:
        raise ValueError(f"--mode must be one of {sorted(MODE_NAMES)}, got {mode}")
    if MODE_KEY in features and mode is not None:
        raise ValueError(f"{dataset.root} already records {MODE_KEY}; it is kept, so drop --mode")
    if MODE_KEY not in features and mode is None:
        raise ValueError(f"{dataset.root} has no {MODE_KEY}: pass --mode (0 autonomous, 1 remote, 2 physical)")


def annotate_dataset(
    repo_id: str,
    root: Path,
    output_root: Path | None = None,
    mode: int | None = None,
    t_fut: int = FUTURE_LENGTH,
    sensor_rate_hz: int | None = None,
) -> LeRobotDataset:
    """Write `root` with fresh `intent.*` labels to `output_root` (default: back to `root`) and load it."""
    root = Path(root)
    target = Path(output_root) if output_root else root
    if output_root and target.exists():
        raise FileExistsError(f"--output-root {target} already exists")
    dataset = LeRobotDataset(repo_id, root=root)
    _check_source(dataset, mode)
    labels, bounds = dataset_labels(dataset, t_fut, sensor_rate_of(dataset.meta.features, sensor_rate_hz))
    if mode is not None:
        labels[MODE_KEY] = np.full(len(labels[FUTURE_KEY]), mode, dtype=np.int64)
    specs = {key: spec for key, spec in label_features(t_fut).items() if key in labels}

    staging = target.with_name(f"{target.name}.annotating")
    unlabelled = target.with_name(f"{target.name}.unlabelled")
    replaced = target.with_name(f"{target.name}.replaced")
    if replaced.exists():
        raise FileExistsError(f"{replaced} is left from an interrupted annotation: restore or delete it first")
    for path in (staging, unlabelled):
        if path.exists():
            shutil.rmtree(path)  # left over from an interrupted run of this command
    source = dataset
    stale = [key for key in (FUTURE_KEY, FUTURE_MASK_KEY) if key in dataset.meta.features]
    if stale:
        # LeRobot refuses to add a feature that exists, so stale labels go first, in a pass of their own.
        source = modify_features(dataset, remove_features=stale, output_dir=unlabelled, repo_id=repo_id)
    labelled = modify_features(
        source, add_features={key: (labels[key], specs[key]) for key in labels}, output_dir=staging, repo_id=repo_id
    )
    # LeRobot's feature editing keeps only the old stats: the labels need theirs for normalization.
    write_stats({**labelled.meta.stats, **label_stats(labels, bounds, specs)}, staging)
    if stale:
        shutil.rmtree(unlabelled)
    for extra in (MANIFEST_PATH, Path("README.md")):
        if (root / extra).is_file():
            shutil.copy2(root / extra, staging / extra)
    if target.exists():
        # Swap by renames, so an interruption leaves either the old or the new dataset at `target`.
        target.rename(replaced)
        staging.rename(target)
        shutil.rmtree(replaced)
    else:
        staging.rename(target)
    return LeRobotDataset(repo_id, root=target)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ur5hrc-annotate", description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", type=Path, required=True, help="the recorded dataset")
    parser.add_argument("--repo-id", default=None, help="dataset id (default: local/<root's name>)")
    parser.add_argument("--output-root", type=Path, default=None, help="write here instead of in place")
    parser.add_argument("--mode", type=int, default=None, help="intent.mode of every frame, for datasets without it")
    parser.add_argument("--t-fut", type=int, default=FUTURE_LENGTH, help="future samples per label")
    parser.add_argument("--sensor-rate-hz", type=int, default=None, help="history rate, if info.json lacks it")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if not (args.root / "meta" / "info.json").is_file():
        print(f"ur5hrc-annotate: error: {args.root} is not a LeRobotDataset (no meta/info.json)", file=sys.stderr)
        return 2
    repo_id = args.repo_id or f"local/{args.root.name}"
    try:
        dataset = annotate_dataset(repo_id, args.root, args.output_root, args.mode, args.t_fut, args.sensor_rate_hz)
    except (ValueError, FileExistsError) as error:
        print(f"ur5hrc-annotate: error: {error}", file=sys.stderr)
        return 2
    print(f"annotated {dataset.num_episodes} episodes, {dataset.num_frames} frames: {dataset.root}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
