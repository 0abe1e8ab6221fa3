"""The intent input X of a dataset frame, as the IDAGC paper defines it.

X = [x, xdot, f_h] in physical interaction (mode 2) and [x, xdot] otherwise
(force channels zero, so every sample has the same width). x is the human
track (`observation.human`), the same signal the `intent.future` label
continues: in physical interaction the hand holds the EE handle, so that track
is the handle's motion (the EE's `observation.motion` sits a fixed tool offset
away from it and would only make every predictor learn that offset).
"""

import numpy as np

MODE_PHYSICAL = 2


def intent_windows(human, force, mode) -> np.ndarray:
    """(N, T_obs, 6) human and force windows and (N,) modes -> X (N, T_obs, 12)."""
    human, force = np.asarray(human, np.float32), np.asarray(force, np.float32)
    physical = (np.asarray(mode).reshape(-1) == MODE_PHYSICAL)[:, None, None]
    return np.concatenate([human, np.where(physical, force, 0.0)], axis=-1).astype(np.float32)
