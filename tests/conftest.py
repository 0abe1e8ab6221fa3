"""Suite-wide settings (CPU only, offline, headless rendering, one thread per process) and shared data."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TOKENIZERS_PARALLELISM", "false")

import pytest  # noqa: E402  (the settings above must precede every import that reads them)

RECORDED_TASKS = ("PHRIObstacle-v0", "RemoteHandover-v0")  # physical interaction and remote cooperation


@pytest.fixture(scope="session")
def recorded_dataset(tmp_path_factory) -> tuple[str, "os.PathLike"]:
    """A tiny real recording, made once per session: 4 expert episodes of a pHRI and a remote task, mixed
    human profiles, 32 px PNG images. Returns (repo_id, root); load it with LeRobotDataset(repo_id, root=root).
    """
    from lerobot_env_ur5hrc.recording.record import RecordConfig, record

    root = tmp_path_factory.mktemp("recorded") / "ur5hrc_tiny"
    repo_id = "local/ur5hrc_tiny"
    record(
        RecordConfig(
            tasks=list(RECORDED_TASKS),
            episodes=4,
            root=root,
            repo_id=repo_id,
            human_profile="mixed",
            seed=0,
            image_size=32,
            video=False,
        )
    )
    return repo_id, root
