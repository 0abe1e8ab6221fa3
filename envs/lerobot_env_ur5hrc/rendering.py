"""Offscreen camera rendering with cheap settings (no shadows, MSAA, reflections, skybox).

Backend: MuJoCo reads MUJOCO_GL when it is first imported; the package `__init__`
sets it to `egl` (headless, works with Mesa llvmpipe) when unset. `MUJOCO_GL=osmesa`
(software, needs libosmesa6) is the alternative where EGL is missing;
`MUJOCO_GL=disable` loads no GL at all (state-only runs).
"""

import os

import mujoco
import numpy as np

from .sim import HIDDEN_GROUP, OBSTACLE_GROUP


class CameraRenderer:
    """Renders named cameras of one model at a fixed size; one GL context per instance."""

    def __init__(self, model: mujoco.MjModel, height: int, width: int):
        try:
            self._renderer = mujoco.Renderer(model, height=height, width=width)
        except Exception as err:  # the GL backends raise a variety of types
            # PyOpenGL binds OSMesa/EGL lazily: a missing library may pass `import mujoco` and fail only here,
            # so this message has the form of the package's import-time one.
            backend = os.environ.get("MUJOCO_GL", "<unset>")
            raise RuntimeError(
                f"MuJoCo could not create an OpenGL context with MUJOCO_GL={backend!r} "
                f"({type(err).__name__}: {str(err).rstrip('.')}). Use MUJOCO_GL=egl (needs libegl1, e.g. Mesa) or "
                "MUJOCO_GL=osmesa (needs libosmesa6), set before the first `import mujoco`, or pass "
                "render_cameras=False (with MUJOCO_GL=disable) for state-only runs."
            ) from err
        scene = self._renderer.scene
        for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION, mujoco.mjtRndFlag.mjRND_SKYBOX):
            scene.flags[flag] = 0
        self._option = mujoco.MjvOption()
        # The obstacles are physically present but the policy must not see them.
        self._option.geomgroup[OBSTACLE_GROUP] = 0
        self._option.geomgroup[HIDDEN_GROUP] = 0
        self.height, self.width = height, width

    def render(self, data: mujoco.MjData, camera: str, out: np.ndarray | None = None) -> np.ndarray:
        self._renderer.update_scene(data, camera=camera, scene_option=self._option)
        return self._renderer.render(out=out)

    def close(self) -> None:
        self._renderer.close()
