"""LeRobot's own libero env (`--env.type=libero`), offline, from the optional install `scripts/setup.sh --libero`
(run in .venv-libero: conftest.py)."""

import json
from pathlib import Path

LIBERO_VENV = Path(__file__).resolve().parents[2] / ".venv-libero"


def test_lerobot_libero_env_steps_offline(run_in_libero_venv):
    proc = run_in_libero_venv([str(Path(__file__).with_name("libero_env_check.py"))])
    lines = [line for line in proc.stdout.splitlines() if line.startswith("RESULT ")]
    assert proc.returncode == 0 and lines, proc.stdout[-3000:] + proc.stderr[-3000:]
    out = json.loads(lines[-1][len("RESULT "):])
    venv = LIBERO_VENV
    # The setup's config and assets, inside the venv: nothing downloaded, nothing asked.
    assert Path(out["config_file"]).is_relative_to(venv), out["config_file"]
    assert Path(out["assets"]).is_relative_to(venv) and (Path(out["assets"]) / "scenes").is_dir(), out["assets"]
    assert out["task"] == ["pick up the alphabet soup and put it in the basket"]
    # What LeRobot's env processor gives a policy, and so the features the recorder writes.
    assert out["features"] == {"observation.images.image": [1, 3, 32, 32],
                               "observation.images.image2": [1, 3, 32, 32], "observation.state": [1, 8]}
    assert out["state_finite"] and not out["success"]
    assert out["physics_reset_diff"] == 0.0  # the physics-only env starts an episode exactly as lerobot-eval
    assert out["replay_state_diff"] < 1e-3 and out["replay_pixel_diff_mean"] < 1.0, out
    # Two render processes write each episode's frames as one does, in episode order (two different episodes).
    assert out["workers_episodes_differ"] and out["workers_frames_equal"], out
