"""LeRobot EnvConfig `ur5_hrc`: `lerobot-eval --env.type=ur5_hrc --env.task=GuidedPlace-v0`.

Features follow LeRobot's hard-coded observation conversion (envs/utils.py):
`agent_pos` -> observation.state, `pixels/<cam>` -> observation.images.<cam>,
any other key k -> observation.k (here force, motion, human).
"""

from dataclasses import dataclass, field

from lerobot.configs import FeatureType, PolicyFeature
from lerobot.envs.configs import EnvConfig
from lerobot.utils.constants import ACTION, OBS_IMAGES, OBS_STATE, OBS_STR

from .env import CAMERAS


@EnvConfig.register_subclass("ur5_hrc")
@dataclass
class UR5HRCEnvConfig(EnvConfig):
    task: str | None = "GuidedPlace-v0"
    fps: int = 10
    human_profile: str = "nominal"
    image_size: int = 128
    obs_window: int = 50
    render_cameras: bool = True
    episode_length: int | None = None  # None: the task's own max_episode_steps
    # WritingAssist's capitals to draw from (e.g. "K", the letter held out of training); None: the task's default.
    letters: str | None = None
    features: dict[str, PolicyFeature] = field(default_factory=dict)
    features_map: dict[str, str] = field(default_factory=dict)

    def __post_init__(self):
        window = (self.obs_window, 6)
        self.features = {
            ACTION: PolicyFeature(type=FeatureType.ACTION, shape=(7,)),
            "agent_pos": PolicyFeature(type=FeatureType.STATE, shape=(13,)),
            "force": PolicyFeature(type=FeatureType.STATE, shape=window),
            "motion": PolicyFeature(type=FeatureType.STATE, shape=window),
            "human": PolicyFeature(type=FeatureType.STATE, shape=window),
        }
        self.features_map = {
            ACTION: ACTION,
            "agent_pos": OBS_STATE,
            "force": f"{OBS_STR}.force",
            "motion": f"{OBS_STR}.motion",
            "human": f"{OBS_STR}.human",
        }
        if self.render_cameras:
            for cam in CAMERAS:
                self.features[f"pixels/{cam}"] = PolicyFeature(
                    type=FeatureType.VISUAL, shape=(self.image_size, self.image_size, 3)
                )
                self.features_map[f"pixels/{cam}"] = f"{OBS_IMAGES}.{cam}"

    @property
    def package_name(self) -> str:
        return "lerobot_env_ur5hrc"

    @property
    def gym_kwargs(self) -> dict:
        kwargs = {
            "human_profile": self.human_profile,
            "image_size": self.image_size,
            "obs_window": self.obs_window,
            "render_cameras": self.render_cameras,
        }
        if self.episode_length is not None:
            kwargs["max_episode_steps"] = self.episode_length
        if self.letters is not None:
            kwargs["task_options"] = {"letters": self.letters}
        return kwargs
