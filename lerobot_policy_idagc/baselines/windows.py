"""The intent input X of a dataset frame, as the IDAGC paper defines it.

In physical interaction (mode 2) the human moves the end effector, so X is the
EE's own track with the interaction force: [x, xdot, f_h]. Otherwise the
human is tracked remotely: X = [x_hand, xdot_hand] (force channels zero, so
every sample has the same width).
"""

import numpy as np

MODE_PHYSICAL = 2


def intent_windows(motion, human, force, mode) -> np.ndarray:
    """(N, T_obs, 6) x3 windows and (N,) modes -> X (N, T_obs, 12)."""
    motion, human, force = (np.asarray(a, np.float32) for a in (motion, human, force))
    physical = (np.asarray(mode).reshape(-1) == MODE_PHYSICAL)[:, None, None]
    track = np.where(physical, motion, human)
    return np.concatenate([track, np.where(physical, force, 0.0)], axis=-1).astype(np.float32)
