"""Fixtures for the IDAGC policy tests: a tiny synthetic LeRobotDataset following docs/data_contract.md.

The signals are learnable on purpose: the 100 Hz hand and EE tracks are sinusoids, so the
future window continues the past one; the force is a spring between hand and EE in
physical interaction; the action is a smooth function of state and force; the front
view shows a blob at the EE's (x, y), so images carry information too.
"""

from pathlib import Path

import numpy as np
import pytest
import torch

T_OBS, T_FUT, FPS, SENSOR_HZ = 50, 100, 10, 100
IMAGE_SIZE = 128
SYNTHETIC_REPO_ID = "local/idagc_synthetic"
TASKS = ["place the plug in the slot the human shows", "hand the cube to the human"]


def contract_features(image_size: int = IMAGE_SIZE) -> dict:
    image = {"dtype": "image", "shape": (image_size, image_size, 3), "names": ["height", "width", "channels"]}
    window = {"dtype": "float32", "shape": (T_OBS, 6), "names": None}
    return {
        "observation.images.front": image,
        "observation.images.wrist": dict(image),
        "observation.state": {"dtype": "float32", "shape": (13,), "names": None},
        "observation.force": window,
        "observation.motion": dict(window),
        "observation.human": dict(window),
        "action": {"dtype": "float32", "shape": (7,), "names": None},
        "intent.future": {"dtype": "float32", "shape": (T_FUT, 6), "names": None},
        "intent.future_mask": {"dtype": "float32", "shape": (T_FUT,), "names": None},
        "intent.mode": {"dtype": "int64", "shape": (1,), "names": None},
    }


def _track(t: np.ndarray, center: np.ndarray, amp: np.ndarray, omega: float, phase: np.ndarray) -> np.ndarray:
    """(len(t), 6) positions and velocities of a per-axis sinusoid."""
    pos = center + amp * np.sin(omega * t[:, None] + phase)
    vel = amp * omega * np.cos(omega * t[:, None] + phase)
    return np.concatenate([pos, vel], axis=1).astype(np.float32)


def _blob_image(xy: np.ndarray, color: np.ndarray, size: int) -> np.ndarray:
    grid = np.linspace(-0.5, 0.5, size)
    yy, xx = np.meshgrid(grid, grid, indexing="ij")
    blob = np.exp(-((xx - xy[0]) ** 2 + (yy - xy[1]) ** 2) / 0.01)
    return (40 + 200 * blob[..., None] * color).clip(0, 255).astype(np.uint8)


def episode_frames(rng: np.random.Generator, mode: int, n_frames: int, image_size: int) -> list[dict]:
    """One episode's frames: windows, state, action and labels from shared 100 Hz tracks."""
    n_sensor = (n_frames - 1) * (SENSOR_HZ // FPS) + T_OBS + T_FUT
    t = np.arange(n_sensor) / SENSOR_HZ
    omega = rng.uniform(2.0, 4.0)
    hand = _track(t, np.array([0.4, 0.0, 0.3]) + rng.normal(0, 0.05, 3), rng.uniform(0.05, 0.15, 3), omega,
                  rng.uniform(0, 2 * np.pi, 3))
    lag = 0.8 if mode == 2 else 0.3
    ee = _track(t, np.array([0.4, 0.0, 0.3]), 0.1 * np.ones(3) * lag, omega, rng.uniform(0, 2 * np.pi, 3))
    if mode == 2:  # coupled: the EE follows the hand through a spring
        ee = 0.7 * hand + 0.3 * ee
    stiffness = 200.0 if mode == 2 else 0.0
    force = np.concatenate([stiffness * (hand[:, :3] - ee[:, :3]), 5.0 * (hand[:, 3:] - ee[:, 3:])], axis=1)
    force = (force + rng.normal(0, 0.05, force.shape)).astype(np.float32)
    frames = []
    for i in range(n_frames):
        now = T_OBS - 1 + i * (SENSOR_HZ // FPS)  # sensor index of the frame's own time
        past = slice(now - T_OBS + 1, now + 1)
        ee_now, f_now = ee[now], force[now]
        q = np.sin(np.arange(6) * 0.3 + ee_now[0] * 3 + ee_now[1]).astype(np.float32)
        gripper = np.float32(0.5 + 0.5 * np.tanh(5 * ee_now[2] - 1.5))
        rotvec = (0.1 * np.cos([ee_now[0], ee_now[1], ee_now[2]])).astype(np.float32)
        state = np.concatenate([q, [gripper], ee_now[:3], rotvec]).astype(np.float32)
        target = ee_now[:3] + 0.1 * ee_now[3:] + 0.0005 * f_now[:3]  # lead the motion, yield to the force
        action = np.concatenate([target, rotvec, [gripper]]).astype(np.float32)
        colour = np.array([1.0, 0.3, 0.2]) if mode == 2 else np.array([0.2, 0.4, 1.0])
        frames.append({
            "observation.images.front": _blob_image(ee_now[:2] - np.array([0.4, 0.0]), colour, image_size),
            "observation.images.wrist": _blob_image(hand[now, :2] - ee_now[:2], colour, image_size),
            "observation.state": state,
            "observation.force": force[past],
            "observation.motion": ee[past],
            "observation.human": hand[past],
            "action": action,
            "intent.future": hand[now + 1: now + 1 + T_FUT],
            "intent.future_mask": np.ones(T_FUT, dtype=np.float32),
            "intent.mode": np.array([mode], dtype=np.int64),
        })
    return frames


def make_synthetic_dataset(root: Path, n_episodes: int = 4, n_frames: int = 24, image_size: int = IMAGE_SIZE,
                           seed: int = 0, drop: tuple[str, ...] = ()):
    """Writes the dataset with LeRobot's recording API; `drop` removes features (key prefixes)."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    features = {k: v for k, v in contract_features(image_size).items() if not k.startswith(drop)}
    rng = np.random.default_rng(seed)
    dataset = LeRobotDataset.create(repo_id=SYNTHETIC_REPO_ID, fps=FPS, features=features, root=root,
                                    robot_type="ur5", use_videos=False)
    for ep in range(n_episodes):
        mode = 2 if ep % 2 == 0 else 1
        for frame in episode_frames(rng, mode, n_frames, image_size):
            frame = {k: v for k, v in frame.items() if k in features}
            dataset.add_frame({**frame, "task": TASKS[ep % len(TASKS)]})
        dataset.save_episode()
    dataset.finalize()
    return root


@pytest.fixture(scope="session")
def synthetic_dataset_root(tmp_path_factory) -> Path:
    return make_synthetic_dataset(tmp_path_factory.mktemp("idagc_data") / "synthetic")


@pytest.fixture(scope="session")
def reduced_dataset_root(tmp_path_factory) -> Path:
    """One camera, no force, no hand track, no intent labels (LIBERO-like plus the EE motion window)."""
    drop = ("observation.images.wrist", "observation.force", "observation.human", "intent.")
    return make_synthetic_dataset(tmp_path_factory.mktemp("idagc_data") / "reduced", n_episodes=2, drop=drop)


def load_batch(root: Path, config, batch_size: int = 8, seed: int = 0, repo_id: str = SYNTHETIC_REPO_ID):
    """(raw training batch, dataset meta): delta-indexed action chunks, uint8 images scaled to [0, 1]."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    dataset = LeRobotDataset(repo_id, root=root,
                             delta_timestamps={"action": [i / FPS for i in config.action_delta_indices]})
    loader = torch.utils.data.DataLoader(dataset, batch_size=batch_size, shuffle=True,
                                         generator=torch.Generator().manual_seed(seed))
    batch = next(iter(loader))
    for key in dataset.meta.camera_keys:
        if batch[key].dtype == torch.uint8:
            batch[key] = batch[key].float() / 255.0
    return batch, dataset.meta


def build_policy(root: Path, repo_id: str = SYNTHETIC_REPO_ID, **config_kwargs):
    """An IDAGC built by LeRobot's own factory from the dataset at root, with its processors; the nested
    settings as dicts (`acting={"compliance_stiffness": None}`)."""
    from lerobot.datasets.lerobot_dataset import LeRobotDatasetMetadata
    from lerobot.policies.factory import make_policy, make_pre_post_processors

    from lerobot_policy_idagc import ActingConfig, ExtrasConfig, IDAGCConfig

    meta = LeRobotDatasetMetadata(repo_id, root=root)
    groups = {"acting": ActingConfig, "extras": ExtrasConfig}  # nested settings given as dicts
    config = IDAGCConfig(**{k: groups[k](**v) if k in groups else v for k, v in config_kwargs.items()})
    policy = make_policy(config, ds_meta=meta)
    preprocessor, postprocessor = make_pre_post_processors(config, dataset_stats=meta.stats)
    return policy, preprocessor, postprocessor, meta


# Helpers as fixtures: under --import-mode=importlib test modules cannot import conftest.
@pytest.fixture(scope="session")
def build_tiny_policy(tiny_idagc_config):
    """build_policy with the suite's tiny config (tests/conftest.py) under the given overrides."""
    def build(root: Path, repo_id: str = SYNTHETIC_REPO_ID, **overrides):
        return build_policy(root, repo_id, **{**tiny_idagc_config, **overrides})

    return build


@pytest.fixture(scope="session")
def load_training_batch():
    return load_batch


@pytest.fixture(scope="session")
def task_strings() -> list[str]:
    return list(TASKS)

