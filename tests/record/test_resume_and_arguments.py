"""ur5hrc-record refuses, in one line and before it creates anything, what would spoil a recording."""

import shutil
from pathlib import Path

import pytest

from lerobot_env_ur5hrc.recording import record as record_module
from lerobot_env_ur5hrc.recording.manifest import MANIFEST_PATH, RecordingManifest

# The settings of the session's `recorded_dataset`.
RECORDED = ["--image-size", "32", "--no-video", "--human-profile", "mixed", "--seed", "0"]


def run_cli(capsys, *arguments: str) -> tuple[int, str]:
    code = record_module.main(["--task", "RemoteHandover-v0", "--episodes", "1", "--repo-id", "local/x", *arguments])
    return code, capsys.readouterr().err


@pytest.mark.parametrize(
    ("flags", "described"),
    [
        (["--seed", "5"], "--seed was 0 when recorded, 5 now"),
        (["--human-profile", "nominal"], "--human-profile was 'mixed' when recorded, 'nominal' now"),
        (["--action-noise", "0.01"], "--action-noise was 0.0 when recorded, 0.01 now"),
        (["--settle-steps", "3"], "--settle-steps was 0 when recorded, 3 now"),
        (["--keep-failed"], "--keep-failed was False when recorded, True now"),
        (["--image-size", "48"], "--image-size was 32 when recorded, 48 now"),
    ],
)
def test_resume_with_another_setting_names_it_and_appends_nothing(recorded_dataset, capsys, flags, described):
    root = Path(recorded_dataset[1])
    before = (root / MANIFEST_PATH).read_text()
    code, error = run_cli(capsys, "--root", str(root), "--resume", *RECORDED, *flags)
    assert code == 2 and described in error and error.startswith("ur5hrc-record: error: --resume:"), error
    assert (root / MANIFEST_PATH).read_text() == before


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--seed", "-1"], "--seed must be >= 0"),
        (["--image-size", "8", "--no-video"], "--image-size must be >= 16"),
        (["--max-attempts", "0"], "--max-attempts must be positive"),
    ],
)
def test_bad_arguments_are_refused_before_the_folder_exists(tmp_path, capsys, flags, message):
    root = tmp_path / "new"
    code, error = run_cli(capsys, "--root", str(root), *flags)
    assert code == 2 and message in error and len(error.strip().splitlines()) == 1, error
    assert not root.exists()


def test_a_root_that_cannot_be_made_is_one_line_of_error(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    code, error = run_cli(capsys, "--root", str(blocker / "dataset"))
    assert code == 2 and error.strip() == f"ur5hrc-record: error: --root {blocker / 'dataset'} cannot be created: " \
                                         f"{blocker} is not a writable folder"


def test_a_recording_that_fails_before_its_first_episode_leaves_no_folder(tmp_path, monkeypatch):
    def broken_renderer(*args, **kwargs):
        raise RuntimeError("no OpenGL")
        yield

    monkeypatch.setattr(record_module, "simulated_episodes", broken_renderer)
    root = tmp_path / "never"
    config = record_module.RecordConfig(tasks=["RemoteHandover-v0"], episodes=1, root=root, repo_id="local/never",
                                        image_size=32, video=False)
    with pytest.raises(RuntimeError, match="no OpenGL"):
        record_module.record(config)
    assert not root.exists()  # a rerun is not blocked by "already exists"


def test_a_folder_without_the_side_file_says_why(recorded_dataset, tmp_path):
    copy = tmp_path / "killed"
    shutil.copytree(recorded_dataset[1], copy)
    (copy / MANIFEST_PATH).unlink()
    with pytest.raises(FileNotFoundError, match="killed before it could finalize"):
        RecordingManifest.read(copy)
