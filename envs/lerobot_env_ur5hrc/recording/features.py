"""The dataset feature spec of docs/data_contract.md, as LeRobotDataset `features`.

Every feature carries `names`; the 100 Hz windows also carry an `info` dict (rate, window length, frame,
units) that LeRobot keeps verbatim in meta/info.json, so the timing of a window travels with the data.
"""

from ..tasks.base import MODE_AUTONOMOUS, MODE_PHYSICAL, MODE_REMOTE

DATASET_FPS = 10
SENSOR_RATE_HZ = 100
FUTURE_LENGTH = 100  # T_fut: 1.0 s of 100 Hz future
ROBOT_TYPE = "ur5"
# SVT-AV1 (LeRobot's default codec) dies with SIGFPE on frames under 28 px: measured, 24 fails, 28 works.
MIN_VIDEO_IMAGE_SIZE = 32

STATE_NAMES = ["q1", "q2", "q3", "q4", "q5", "q6", "gripper", "ee_x", "ee_y", "ee_z", "ee_rx", "ee_ry", "ee_rz"]
ACTION_NAMES = ["x", "y", "z", "rx", "ry", "rz", "gripper"]
WRENCH_NAMES = ["fx", "fy", "fz", "tx", "ty", "tz"]
POSITION_VELOCITY_NAMES = ["x", "y", "z", "vx", "vy", "vz"]

CAMERA_KEYS = ("observation.images.front", "observation.images.wrist")
HISTORY_KEYS = ("observation.force", "observation.motion", "observation.human")
FUTURE_KEY = "intent.future"
FUTURE_MASK_KEY = "intent.future_mask"
MODE_KEY = "intent.mode"
GOAL_KEY = "intent.goal"
GOAL_MASK_KEY = "intent.goal_mask"
LABEL_KEYS = (FUTURE_KEY, FUTURE_MASK_KEY, MODE_KEY, GOAL_KEY, GOAL_MASK_KEY)
# The scripted human's own plan (env.human_plan): neither a policy input nor a training label; the bench's
# oracle reads it to bound what any intent predictor could reach in this simulator.
PLAN_KEY = "privileged.human_plan"

MODE_NAMES = {MODE_AUTONOMOUS: "autonomous", MODE_REMOTE: "remote cooperation", MODE_PHYSICAL: "physical interaction"}


def _history_window(t_obs: int, names: list[str], frame: str, units: str, content: str) -> dict:
    return {
        "dtype": "float32",
        "shape": (t_obs, len(names)),
        "names": {"axes": ["time", "channel"], "channel": names},
        "info": {
            "rate_hz": SENSOR_RATE_HZ,
            "window": "history",
            "length": t_obs,
            "row_0": f"oldest sample, {(t_obs - 1) / SENSOR_RATE_HZ:.2f} s before the frame",
            "row_-1": "sample at the frame's own time",
            "frame": frame,
            "units": units,
            "content": content,
        },
    }


def label_features(t_fut: int = FUTURE_LENGTH) -> dict:
    """The `intent.*` training labels (outside `observation.*`, so they are never policy inputs)."""
    return {
        FUTURE_KEY: {
            "dtype": "float32",
            "shape": (t_fut, len(POSITION_VELOCITY_NAMES)),
            "names": {"axes": ["time", "channel"], "channel": POSITION_VELOCITY_NAMES},
            "info": {
                "rate_hz": SENSOR_RATE_HZ,
                "window": "future",
                "length": t_fut,
                "row_0": f"sample {1000 // SENSOR_RATE_HZ} ms after the frame's time",
                "row_-1": f"sample {t_fut / SENSOR_RATE_HZ:.2f} s after the frame's time",
                "frame": "robot base",
                "units": "m, m/s",
                "content": "future human-hand position and velocity, derived from later observation.human windows",
            },
        },
        FUTURE_MASK_KEY: {
            "dtype": "float32",
            "shape": (t_fut,),
            "names": ["future_step"],
            "info": {"content": "1 where the future sample lies inside the episode, 0 where the last one is held"},
        },
        MODE_KEY: {
            "dtype": "int64",
            "shape": (1,),
            "names": ["mode"],
            "info": {"content": "collaboration mode", "values": {str(k): v for k, v in MODE_NAMES.items()}},
        },
        GOAL_KEY: {
            "dtype": "float32",
            "shape": (3,),
            "names": ["x", "y", "z"],
            "info": {"frame": "robot base", "units": "m",
                     "content": "where the current phase takes the TCP when the cameras show it (the env's "
                                "scene_goal: goal B, the named object, the slot); 0 where intent.goal_mask is 0"},
        },
        GOAL_MASK_KEY: {
            "dtype": "float32",
            "shape": (1,),
            "names": ["valid"],
            "info": {"content": "1 where intent.goal holds a goal, 0 where the human's hand leads"},
        },
    }


def dataset_features(t_obs: int, image_size: int, use_videos: bool, t_fut: int = FUTURE_LENGTH) -> dict:
    """All recorded features for windows of `t_obs` samples and square camera images of `image_size`."""
    if t_obs < SENSOR_RATE_HZ // DATASET_FPS:
        # Consecutive windows must overlap or touch, else the label cannot be assembled from them.
        raise ValueError(f"T_obs={t_obs} is shorter than one frame period ({SENSOR_RATE_HZ // DATASET_FPS} samples)")
    if image_size <= 0:
        raise ValueError(f"image_size must be positive, got {image_size}")
    camera = {
        "dtype": "video" if use_videos else "image",
        "shape": (image_size, image_size, 3),
        "names": ["height", "width", "channels"],
    }
    features = {key: dict(camera) for key in CAMERA_KEYS}
    features["observation.state"] = {"dtype": "float32", "shape": (len(STATE_NAMES),), "names": STATE_NAMES}
    features["observation.force"] = _history_window(
        t_obs, WRENCH_NAMES, "F/T sensor", "N, Nm", "gravity-compensated wrist wrench"
    )
    features["observation.motion"] = _history_window(
        t_obs, POSITION_VELOCITY_NAMES, "robot base", "m, m/s", "end-effector position and velocity"
    )
    features["observation.human"] = _history_window(
        t_obs, POSITION_VELOCITY_NAMES, "robot base", "m, m/s", "tracked human-hand position and velocity"
    )
    features["action"] = {"dtype": "float32", "shape": (len(ACTION_NAMES),), "names": ACTION_NAMES}
    features.update(label_features(t_fut))
    features[PLAN_KEY] = {
        "dtype": "float32",
        "shape": (t_fut, 3),
        "names": {"axes": ["time", "channel"], "channel": ["x", "y", "z"]},
        "info": {"rate_hz": SENSOR_RATE_HZ, "window": "future", "length": t_fut, "frame": "robot base", "units": "m",
                 "content": "privileged: the scripted human's intended hand (or handle) position under its plan "
                            "as of the frame; redirects it has not yet made are not in it"},
    }
    return features
