"""A GL backend that cannot load gives an error that names it and the alternatives.

A missing GL library fails either at `import mujoco` (ImportError) or, as PyOpenGL binds it lazily, only
when the first camera context is made (RuntimeError): the tests accept both and check what the user reads,
the last line of the traceback. Also: a camera size given as a numpy integer, and step() before reset().
"""

import ctypes.util
import os
import subprocess
import sys

import numpy as np
import pytest

SNIPPET = (
    "from lerobot_env_ur5hrc import UR5HRCEnv\n"
    "env = UR5HRCEnv(task='PHRIObstacle', render_cameras=True, image_size=32)\n"
    "env.reset(seed=0)\n"
)


def run_with(backend: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "MUJOCO_GL": backend, "DISPLAY": "", "PYOPENGL_PLATFORM": ""}
    return subprocess.run([sys.executable, "-c", SNIPPET], capture_output=True, text=True, env=env, timeout=120)


def final_error(result: subprocess.CompletedProcess) -> str:
    """The package's own error, printed last (after the GL library's chained causes)."""
    assert result.returncode != 0, result.stderr[-2000:]
    start = max(result.stderr.rfind(f"\n{kind}: MuJoCo could not") for kind in ("ImportError", "RuntimeError"))
    assert start >= 0, result.stderr[-2000:]
    return result.stderr[start:]


def test_no_display_for_glx_raises_a_clear_error():
    error = final_error(run_with("glx"))
    assert "MUJOCO_GL='glx'" in error and "MUJOCO_GL=egl" in error and "osmesa" in error, error


@pytest.mark.skipif(ctypes.util.find_library("OSMesa") is not None, reason="OSMesa is installed here")
def test_missing_osmesa_library_raises_a_clear_error():
    error = final_error(run_with("osmesa"))
    assert "MUJOCO_GL='osmesa'" in error and "MUJOCO_GL=egl" in error and "render_cameras=False" in error, error


def test_state_only_runs_without_any_gl():
    env = {**os.environ, "MUJOCO_GL": "disable"}
    snippet = SNIPPET.replace("render_cameras=True", "render_cameras=False") + "env.step(env.action_space.sample())\n"
    result = subprocess.run([sys.executable, "-c", snippet], capture_output=True, text=True, env=env, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]


def test_numpy_integer_image_size_renders_at_that_size():
    from lerobot_env_ur5hrc import UR5HRCEnv

    env = UR5HRCEnv(task="GuidedPlace", image_size=np.int64(32))
    obs, _ = env.reset(seed=0)
    assert env.image_size == 32 and type(env.image_size) is int
    assert obs["pixels"]["front"].shape == (32, 32, 3) and env.observation_space["pixels"]["wrist"].shape == (32, 32, 3)
    env.close()
    with pytest.raises(ValueError, match="image_size must be an int"):
        UR5HRCEnv(task="GuidedPlace", image_size=32.0)


def test_the_unwrapped_env_stepped_before_reset_names_the_fix():
    from lerobot_env_ur5hrc import UR5HRCEnv

    env = UR5HRCEnv(task="PHRIObstacle", render_cameras=False)
    with pytest.raises(RuntimeError, match=r"call reset\(\) before step\(\)"):
        env.step(env.action_space.sample())
    env.reset(seed=0)
    env.step(env.action_space.sample())  # and works once reset
