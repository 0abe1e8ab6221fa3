"""MuJoCo UR5 human-robot collaboration simulator (LeRobot env plugin).

Gym ids: lerobot_env_ur5hrc/{PHRIObstacle,RemoteHandover,GuidedPlace,WritingAssist}-v0.
LeRobot: `--env.type=ur5_hrc --env.task=GuidedPlace-v0` (see lerobot_config.py).
"""

import os
import sys

# MuJoCo picks its GL backend when first imported: default to headless EGL (osmesa is the alternative).
os.environ.setdefault("MUJOCO_GL", "egl")
try:
    import mujoco  # noqa: F401, E402
except Exception as err:  # a missing GL library surfaces as AttributeError/OSError deep inside PyOpenGL
    raise ImportError(
        f"MuJoCo could not load its OpenGL backend MUJOCO_GL={os.environ['MUJOCO_GL']!r} "
        f"({type(err).__name__}: {err}). Use MUJOCO_GL=egl (needs libegl1, e.g. Mesa), MUJOCO_GL=osmesa "
        "(needs libosmesa6), or MUJOCO_GL=disable for state-only runs (render_cameras=False)."
    ) from err

import gymnasium as gym  # noqa: E402

from .env import UR5HRCEnv  # noqa: E402
from .experts import make_expert  # noqa: E402
from .human import PROFILES  # noqa: E402
from .tasks import TASKS  # noqa: E402

for _name, _cls in TASKS.items():
    _id = f"lerobot_env_ur5hrc/{_name}-v0"
    if _id not in gym.registry:
        gym.register(id=_id, entry_point="lerobot_env_ur5hrc.env:UR5HRCEnv",
                     max_episode_steps=_cls.max_episode_steps, kwargs={"task": _name})

# LeRobot's plugin discovery imports this package after LeRobot itself: register the EnvConfig then.
# Simulator-only users skip LeRobot's multi-second import (or `import lerobot_env_ur5hrc.lerobot_config`).
if "lerobot" in sys.modules:
    from . import lerobot_config  # noqa: F401, E402

__all__ = ["PROFILES", "TASKS", "UR5HRCEnv", "make_expert"]
