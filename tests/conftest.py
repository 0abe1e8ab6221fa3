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


# Tiny but complete IDAGC: every branch on except the spectrogram ResNet, which the component tests cover.
TINY_IDAGC_CONFIG = dict(
    dim_model=32, n_layers=2, n_heads=2, dim_feedforward=64, head_hidden_dim=64,
    intent_dim=32, intent_heads=2, intent_past_layers=1, intent_future_layers=1, intent_decoder_layers=1,
    intent_dim_feedforward=64, latent_dim=8, spatial_softmax_keypoints=8, image_resize=32,
    force_spectrogram=False, force_conv_channels=16, force_conv_layers=3, dropout=0.0, device="cpu",
)


@pytest.fixture(scope="session")
def tiny_idagc_config() -> dict:
    return dict(TINY_IDAGC_CONFIG)


@pytest.fixture(scope="session")
def tiny_train_flags() -> list[str]:
    """TINY_IDAGC_CONFIG as lerobot-train flags."""
    return [f"--policy.{k}={str(v).lower() if isinstance(v, bool) else v}" for k, v in TINY_IDAGC_CONFIG.items()]
