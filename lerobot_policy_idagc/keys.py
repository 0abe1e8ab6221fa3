"""The policy's side of the data contract (docs/data_contract.md): feature keys and collaboration modes.

One source for the policy; the recorder keeps its own (lerobot_env_ur5hrc.recording.features), and a test
checks that the two agree. A dataset must use these names: LeRobot 0.6.1's `--rename_map` applies only to a
pretrained policy (lerobot/configs/train.py), so a recording with other names is renamed before training.
"""

STATE = "observation.state"
FORCE = "observation.force"  # (T_obs, 6) F/T wrench at 100 Hz, sensor frame
MOTION = "observation.motion"  # (T_obs, 6) EE position and velocity at 100 Hz
HUMAN = "observation.human"  # (T_obs, 6) tracked hand position and velocity at 100 Hz
ACTION = "action"
TASK_EMBEDDING = "observation.language.embedding"  # added by the preprocessor from the `task` string

# Training labels: outside `observation.*`, so LeRobot never makes them policy inputs.
FUTURE = "intent.future"  # (T_fut, 6) the hand's future position and velocity
FUTURE_MASK = "intent.future_mask"  # (T_fut,) 1 where the future lies inside the episode
MODE = "intent.mode"  # (1,) the collaboration mode below
GOAL = "intent.goal"  # (3,) where the phase takes the TCP when the cameras show it, base frame, m
GOAL_MASK = "intent.goal_mask"  # (1,) 1 where intent.goal holds a goal
LABELS = (FUTURE, FUTURE_MASK, MODE, GOAL, GOAL_MASK)

MODE_AUTONOMOUS, MODE_REMOTE, MODE_PHYSICAL = 0, 1, 2
NUM_MODES = 3
