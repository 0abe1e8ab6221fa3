"""A GL backend that cannot load gives an error that names it and the alternatives."""

import ctypes.util
import os
import subprocess
import sys

import pytest

SNIPPET = (
    "from lerobot_env_ur5hrc import UR5HRCEnv\n"
    "env = UR5HRCEnv(task='PHRIObstacle', render_cameras=True, image_size=32)\n"
    "env.reset(seed=0)\n"
)


def run_with(backend: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "MUJOCO_GL": backend, "DISPLAY": "", "PYOPENGL_PLATFORM": ""}
    return subprocess.run([sys.executable, "-c", SNIPPET], capture_output=True, text=True, env=env, timeout=120)


def test_no_display_for_glx_raises_a_clear_error():
    result = run_with("glx")
    assert result.returncode != 0
    assert "MUJOCO_GL=glx" in result.stderr and "MUJOCO_GL=egl" in result.stderr and "osmesa" in result.stderr


@pytest.mark.skipif(ctypes.util.find_library("OSMesa") is not None, reason="OSMesa is installed here")
def test_missing_osmesa_library_raises_a_clear_import_error():
    result = run_with("osmesa")
    assert result.returncode != 0
    assert "ImportError: MuJoCo could not load its OpenGL backend MUJOCO_GL='osmesa'" in result.stderr
    assert "MUJOCO_GL=egl" in result.stderr and "render_cameras=False" in result.stderr


def test_state_only_runs_without_any_gl():
    env = {**os.environ, "MUJOCO_GL": "disable"}
    snippet = SNIPPET.replace("render_cameras=True", "render_cameras=False") + "env.step(env.action_space.sample())\n"
    result = subprocess.run([sys.executable, "-c", snippet], capture_output=True, text=True, env=env, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
