"""meta/ur5hrc_recording.json: how a dataset was recorded, next to LeRobot's own meta files.

LeRobot rewrites meta/info.json from a typed record on every saved episode and drops unknown top-level
keys, so the recording-wide facts (windows, rates, frames, tasks, profiles, seeds, per-episode outcome)
live in this side file. Resuming reads it to continue the seed sequence instead of repeating episodes.
"""

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .features import DATASET_FPS, FUTURE_LENGTH, MODE_NAMES, SENSOR_RATE_HZ

MANIFEST_PATH = Path("meta/ur5hrc_recording.json")
FORMAT = "ur5hrc-recording/1"

FRAMES = {
    "positions": "metres, robot base frame",
    "velocities": "m/s, robot base frame",
    "orientations": "rotation vector relative to the tool-down orientation, rad",
    "wrench": "N and Nm in the F/T sensor frame, gravity and tool-inertia compensated",
    "window rows": "history: row 0 oldest, row -1 at the frame's time; future: row 0 10 ms after it",
}


@dataclass
class EpisodeRecord:
    episode_index: int
    task: str
    instruction: str
    human_profile: str
    seed: int
    success: bool
    frames: int
    modes: list[int]
    intent_change_frames: list[int] = field(default_factory=list)


@dataclass
class RecordingManifest:
    t_obs: int
    image_size: int
    video: bool
    tasks: list[str]
    human_profile: str
    seed: int
    action_noise: float = 0.0  # m, std of the DART noise on the executed position set-point
    settle_steps: int = 0  # expert steps recorded after each success
    keep_failed: bool | None = None  # unsuccessful episodes kept too; None in manifests written before it was noted
    t_fut: int = FUTURE_LENGTH
    fps: int = DATASET_FPS
    sensor_rate_hz: int = SENSOR_RATE_HZ
    frames: dict = field(default_factory=lambda: dict(FRAMES))
    modes: dict = field(default_factory=lambda: {str(k): v for k, v in MODE_NAMES.items()})
    next_attempt: int = 0
    dropped_episodes: int = 0
    episodes: list[EpisodeRecord] = field(default_factory=list)
    format: str = FORMAT

    def write(self, root: Path) -> None:
        path = Path(root) / MANIFEST_PATH
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(asdict(self), indent=2) + "\n")

    @classmethod
    def read(cls, root: Path) -> "RecordingManifest":
        path = Path(root) / MANIFEST_PATH
        if not path.is_file():
            if (Path(root) / "meta" / "info.json").is_file():  # a LeRobot dataset whose recorder never finished
                raise FileNotFoundError(
                    f"{path} not found: the recorder that wrote {root} was killed before it could finalize "
                    f"(SIGKILL, power loss) or {root} was not written by ur5hrc-record; record into a new --root"
                )
            raise FileNotFoundError(f"{path} not found: {root} was not written by ur5hrc-record")
        raw = json.loads(path.read_text())
        if raw.get("format") != FORMAT:
            raise ValueError(f"{path} has format {raw.get('format')!r}, expected {FORMAT!r}")
        raw["episodes"] = [EpisodeRecord(**episode) for episode in raw["episodes"]]
        return cls(**raw)
