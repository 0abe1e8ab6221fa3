"""LIBERO lives in .venv-libero (LeRobot's libero extra pins an older MuJoCo than the UR5 simulator's), made by
the optional install `bash scripts/setup.sh --libero`: these tests run their checks there in a subprocess and
are skipped, saying so, only where that venv is absent."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
LIBERO_VENV = REPO / ".venv-libero"


@pytest.fixture(scope="session")
def libero_python() -> Path:
    python = LIBERO_VENV / "bin" / "python"
    if not python.exists():
        pytest.skip(f"the optional LIBERO install is absent ({LIBERO_VENV}): run `bash scripts/setup.sh --libero`")
    return python


@pytest.fixture(scope="session")
def run_in_libero_venv(libero_python):
    def run(args: list[str], timeout: float = 600) -> subprocess.CompletedProcess:
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
        env.update(MUJOCO_GL=env.get("MUJOCO_GL", "egl"), HF_HUB_OFFLINE="1", OMP_NUM_THREADS="1",
                   TOKENIZERS_PARALLELISM="false")
        # No terminal and no standard input: `import libero.libero` must not ask its first-use question.
        return subprocess.run([str(libero_python), *args], cwd=REPO, env=env, stdin=subprocess.DEVNULL,
                              capture_output=True, text=True, timeout=timeout)

    return run
