"""`ur5hrc-edit`: drop episodes from a recording, or split it in two by episode indices.

    ur5hrc-edit drop --root DIR --episodes 0 3 --out NEW_DIR
    ur5hrc-edit split --root DIR --episodes 0 1 2 --out A --rest-out B

LeRobot's `lerobot-edit-dataset` (delete_episodes, split, merge) fails on the (T, 6) window features: the
`datasets` library cannot take rows of its Array2D columns through pandas ("'PandasArrayExtensionDtype'
object has no attribute 'v'", datasets issue 8375; merge: LeRobot issue 2445). This tool copies frame by
frame into a new LeRobotDataset with the same features, fps, robot type and video setting instead: the
numeric features are bit-equal, PNG images too; videos are decoded and encoded again. The episodes keep
their order and are renumbered from 0; the recorder's side file goes along with only their entries, so
`ur5hrc-record --resume` on an output continues the seed sequence.
"""

import argparse
import shutil
import signal
import sys
from pathlib import Path

import numpy as np
from lerobot.datasets.lerobot_dataset import LeRobotDataset
from lerobot.utils.constants import DEFAULT_FEATURES

from .card import write_dataset_card
from .image_embedding import batched_image_embedding
from .interrupts import Interrupted, stop_signals_interrupt
from .manifest import MANIFEST_PATH, RecordingManifest


def _frame(item: dict, features: dict) -> dict:
    """A dataset item (torch, images CHW in [0, 1]) as the frame `add_frame` takes back."""
    frame = {"task": item["task"]}
    for key, ft in features.items():
        value = item[key].numpy()
        if ft["dtype"] in ("image", "video"):  # uint8 / 255 in float32 rounds back exactly
            value = np.round(value.transpose(1, 2, 0) * 255).astype(np.uint8)
        frame[key] = value.reshape(ft["shape"])  # (1,) features come back as scalars
    return frame


def _check_out(out: Path, flag: str) -> None:
    if out.exists():
        raise FileExistsError(f"{flag} {out} already exists: choose a new folder (or delete it first)")


def copy_episodes(source: LeRobotDataset, episodes: list[int], out: Path, repo_id: str) -> LeRobotDataset:
    """Write `episodes` of `source`, in their order, as a new dataset in `out`; nothing is left on failure."""
    _check_out(out, "--out")  # before the try: a folder that was there must never be removed
    features = {key: ft for key, ft in source.meta.features.items() if key not in DEFAULT_FEATURES}
    try:
        target = LeRobotDataset.create(repo_id, source.meta.fps, features, root=out,
                                       robot_type=source.meta.robot_type, use_videos=bool(source.meta.video_keys))
        with batched_image_embedding():
            for episode in episodes:
                meta = source.meta.episodes[episode]
                for index in range(meta["dataset_from_index"], meta["dataset_to_index"]):
                    target.add_frame(_frame(source[index], features))
                target.save_episode(parallel_encoding=False)
        target.finalize()
        if (Path(source.root) / MANIFEST_PATH).is_file():
            manifest = RecordingManifest.read(source.root)
            kept = {old: new for new, old in enumerate(episodes)}
            manifest.episodes = [record for record in manifest.episodes if record.episode_index in kept]
            for record in manifest.episodes:
                record.episode_index = kept[record.episode_index]
            manifest.write(out)  # next_attempt stays: a resumed output never reruns a recorded seed
            write_dataset_card(out, manifest, target.meta.info, repo_id)
    except BaseException:
        shutil.rmtree(out, ignore_errors=True)  # a half-written copy would block a rerun
        raise
    return target


def _check_episodes(episodes: list[int], total: int, root: Path) -> list[int]:
    bad = sorted({e for e in episodes if not 0 <= e < total})
    if bad:
        raise ValueError(f"--episodes {' '.join(map(str, bad))}: {root} holds episodes 0 to {total - 1}")
    return sorted(set(episodes))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ur5hrc-edit", description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    for name, help_text in (("drop", "copy the recording without the given episodes"),
                            ("split", "copy the given episodes to --out and the others to --rest-out")):
        command = commands.add_parser(name, help=help_text, description=help_text)
        command.add_argument("--root", type=Path, required=True, help="the recording to read (left unchanged)")
        command.add_argument("--episodes", type=int, nargs="+", required=True, help="episode indices")
        command.add_argument("--out", type=Path, required=True, help="new dataset folder (must not exist)")
        if name == "split":
            command.add_argument("--rest-out", type=Path, required=True, help="new folder for the other episodes")
        command.add_argument("--repo-id", default=None, help="id of the new dataset(s); default local/<folder name>")
    return parser


def plan(args: argparse.Namespace) -> tuple[LeRobotDataset, list[tuple[Path, list[int]]]]:
    """The source and each output folder with its episodes, refused before anything is written."""
    if not (Path(args.root) / "meta" / "info.json").is_file():
        raise FileNotFoundError(f"--root {args.root} holds no LeRobot dataset (no meta/info.json)")
    source = LeRobotDataset(f"local/{Path(args.root).name}", root=args.root)
    chosen = _check_episodes(args.episodes, source.meta.total_episodes, args.root)
    rest = [e for e in range(source.meta.total_episodes) if e not in chosen]
    outputs = [("--out", Path(args.out), rest if args.command == "drop" else chosen)]
    if args.command == "split":
        outputs.append(("--rest-out", Path(args.rest_out), rest))
        if outputs[0][1].absolute() == outputs[1][1].absolute():
            raise ValueError("--out and --rest-out must be two different folders")
    for flag, out, episodes in outputs:
        _check_out(out, flag)
        if not episodes:
            raise ValueError(f"{flag} {out} would hold no episode: LeRobot cannot write an empty dataset")
    return source, [(out, episodes) for _, out, episodes in outputs]


def write(source: LeRobotDataset, outputs: list[tuple[Path, list[int]]], repo_id: str | None) -> None:
    done = []
    try:
        for out, episodes in outputs:
            copy_episodes(source, episodes, out, repo_id or f"local/{out.name}")
            done.append(out)
    except BaseException:
        for out in done:  # split: both outputs or neither
            shutil.rmtree(out, ignore_errors=True)
        raise


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        source, outputs = plan(args)
    except (ValueError, OSError) as error:
        print(f"ur5hrc-edit: error: {error}", file=sys.stderr)
        return 2
    try:
        with stop_signals_interrupt():
            write(source, outputs, args.repo_id)
    except KeyboardInterrupt as stop:
        print("ur5hrc-edit: interrupted; no output was left behind", file=sys.stderr)
        return 128 + (stop.signum if isinstance(stop, Interrupted) else signal.SIGINT)
    except OSError as error:  # disk full, permissions
        print(f"ur5hrc-edit: error: {error}", file=sys.stderr)
        return 1
    for out, episodes in outputs:
        print(f"wrote {len(episodes)} episodes to {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
