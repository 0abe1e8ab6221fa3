"""ur5hrc-edit on a real recording: the kept episodes come back bit-equal, the side file follows them."""

import re
from importlib.metadata import entry_points
from pathlib import Path

import numpy as np
import pytest
from lerobot.datasets.lerobot_dataset import LeRobotDataset

from lerobot_env_ur5hrc.recording import record as record_module
from lerobot_env_ur5hrc.recording.edit import main as edit_main
from lerobot_env_ur5hrc.recording.manifest import RecordingManifest

NUMERIC = ("observation.force", "observation.human", "intent.future", "action", "intent.mode", "frame_index",
           "timestamp")


def episodes_of(root: Path) -> list[dict]:
    """Per episode: numeric columns as stored, front images as uint8, task strings."""
    dataset = LeRobotDataset(f"local/{root.name}", root=root)
    table = dataset.hf_dataset.select_columns(["episode_index", "task_index", *NUMERIC]).with_format("numpy")
    columns = {key: np.asarray(table[key]) for key in ("episode_index", "task_index", *NUMERIC)}
    images = dataset.hf_dataset.select_columns(["observation.images.front"]).with_format(None)  # PIL images
    columns["front"] = np.stack([np.asarray(image) for image in images["observation.images.front"]])
    task_names = {int(index): task for task, index in dataset.meta.tasks["task_index"].items()}
    columns["task"] = np.array([task_names[int(index)] for index in columns.pop("task_index")])
    episode_index = columns.pop("episode_index")
    return [{key: values[episode_index == e] for key, values in columns.items()} for e in range(dataset.num_episodes)]


def assert_same_episodes(copied: list[dict], original: list[dict]) -> None:
    assert len(copied) == len(original)
    for new, old in zip(copied, original, strict=True):
        assert new.keys() == old.keys()
        for key in old:
            assert new[key].shape == old[key].shape and new[key].dtype == old[key].dtype, key
            np.testing.assert_array_equal(new[key], old[key], err_msg=key)


def test_split_writes_both_parts_bit_equal_with_their_side_file(recorded_dataset, tmp_path):
    source = Path(recorded_dataset[1])
    original, manifest = episodes_of(source), RecordingManifest.read(source)
    part, rest = tmp_path / "part", tmp_path / "rest"
    assert edit_main(["split", "--root", str(source), "--episodes", "3", "0", "--out", str(part),
                      "--rest-out", str(rest)]) == 0
    assert_same_episodes(episodes_of(part), [original[0], original[3]])
    assert_same_episodes(episodes_of(rest), [original[1], original[2]])
    assert LeRobotDataset("local/part", root=part).meta.features == LeRobotDataset("x/y", root=source).meta.features
    copied = RecordingManifest.read(part)
    assert [e.episode_index for e in copied.episodes] == [0, 1]
    assert [e.seed for e in copied.episodes] == [manifest.episodes[0].seed, manifest.episodes[3].seed]
    assert copied.next_attempt == manifest.next_attempt


def test_drop_keeps_the_rest_and_the_copy_resumes_with_new_seeds(recorded_dataset, tmp_path):
    source = Path(recorded_dataset[1])
    out = tmp_path / "dropped"
    assert edit_main(["drop", "--root", str(source), "--episodes", "1", "2", "--out", str(out)]) == 0
    assert_same_episodes(episodes_of(out), [episodes_of(source)[i] for i in (0, 3)])

    recorded_seeds = {e.seed for e in RecordingManifest.read(source).episodes}
    record_module.record(record_module.RecordConfig(tasks=["RemoteHandover-v0"], episodes=1, root=out,
                                                    repo_id="local/dropped", human_profile="mixed", image_size=32,
                                                    video=False, resume=True))
    assert LeRobotDataset("local/dropped", root=out).num_episodes == 3
    assert RecordingManifest.read(out).episodes[-1].seed not in recorded_seeds


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["drop", "--episodes", "4"], "--episodes 4: .* holds episodes 0 to 3"),
        (["drop", "--episodes", "0", "1", "2", "3"], "would hold no episode"),
        (["split", "--episodes", "0", "--rest-out", "{out}"], "two different folders"),
        (["drop", "--episodes", "0", "--out", "{existing}"], "already exists: choose a new folder"),
    ],
)
def test_bad_requests_are_refused_before_anything_is_written(recorded_dataset, tmp_path, capsys, arguments, message):
    existing = tmp_path / "existing"
    existing.mkdir()
    out = tmp_path / "out"
    argv = [a.format(out=out, existing=existing) for a in arguments]
    if "--out" not in argv:
        argv += ["--out", str(out)]
    assert edit_main([*argv, "--root", str(recorded_dataset[1])]) == 2
    error = capsys.readouterr().err
    assert error.startswith("ur5hrc-edit: error: ") and len(error.strip().splitlines()) == 1, error
    assert re.search(message, error), error
    assert not out.exists() and not any(existing.iterdir())


def test_the_console_script_is_installed():
    (script,) = entry_points(group="console_scripts", name="ur5hrc-edit")
    assert script.load() is edit_main
