"""The real LeRobot entry points: `lerobot-train --policy.type=idagc` (and --resume) and `lerobot-eval`."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

BIN = Path(sys.executable).parent
ENV = {**os.environ, "OMP_NUM_THREADS": "1", "HF_HUB_OFFLINE": "1", "MUJOCO_GL": "egl"}


def _run(args: list[str], timeout: int = 300) -> subprocess.CompletedProcess:
    result = subprocess.run(args, capture_output=True, text=True, timeout=timeout, env=ENV)
    assert result.returncode == 0, f"{args[0]} failed:\n{result.stdout[-2000:]}\n{result.stderr[-4000:]}"
    return result


def _train_args(root: Path, repo_id: str, output_dir: Path, flags: list[str]) -> list[str]:
    return [
        str(BIN / "lerobot-train"), "--policy.type=idagc", f"--dataset.repo_id={repo_id}", f"--dataset.root={root}",
        f"--output_dir={output_dir}", "--policy.push_to_hub=false", "--num_workers=0", "--batch_size=4",
        "--steps=10", "--save_freq=10", "--log_freq=5", "--wandb.enable=false", *flags,
    ]


@pytest.fixture(scope="module")
def trained_run(recorded_dataset, tiny_train_flags, tmp_path_factory) -> Path:
    """10 steps of a tiny IDAGC on the simulator's recording (tests/conftest.py)."""
    repo_id, root = recorded_dataset
    output_dir = tmp_path_factory.mktemp("idagc_train") / "run"  # must not exist yet
    _run(_train_args(Path(root), repo_id, output_dir, tiny_train_flags))
    return output_dir


def test_lerobot_train_writes_a_complete_checkpoint(trained_run):
    model_dir = trained_run / "checkpoints" / "000010" / "pretrained_model"
    for name in ("config.json", "model.safetensors", "train_config.json",
                 "policy_preprocessor.json", "policy_postprocessor.json"):
        assert (model_dir / name).is_file(), name
    config = json.loads((model_dir / "config.json").read_text())
    assert config["type"] == "idagc" and config["dim_model"] == 32
    preprocessor = json.loads((model_dir / "policy_preprocessor.json").read_text())
    step = next(s for s in preprocessor["steps"] if s["registry_name"] == "idagc_task_embedding")
    assert len(step["config"]["tasks"]) >= 2  # the recording's task strings, cached and saved


def test_lerobot_train_resume_continues_from_the_checkpoint(trained_run):
    config_path = trained_run / "checkpoints" / "last" / "pretrained_model" / "train_config.json"
    result = _run([str(BIN / "lerobot-train"), f"--config_path={config_path}", "--resume=true", "--steps=20"])
    state = json.loads((trained_run / "checkpoints" / "000020" / "training_state" / "training_step.json").read_text())
    assert state["step"] == 20
    log = result.stdout + result.stderr
    assert "step:15" in log and "step:5 " not in log  # it went on from step 10 instead of starting over


def test_lerobot_eval_runs_the_checkpoint_in_the_simulator(trained_run, recorded_dataset, tmp_path):
    repo_id, root = recorded_dataset
    image_size = json.loads((Path(root) / "meta" / "info.json").read_text())[
        "features"]["observation.images.front"]["shape"][0]
    output_dir = tmp_path / "eval"
    _run([
        str(BIN / "lerobot-eval"), f"--policy.path={trained_run / 'checkpoints' / 'last' / 'pretrained_model'}",
        "--env.type=ur5_hrc", "--env.task=PHRIObstacle-v0", f"--env.image_size={image_size}",
        "--env.episode_length=8", "--eval.n_episodes=1", "--eval.batch_size=1", "--eval.use_async_envs=false",
        "--policy.device=cpu", f"--output_dir={output_dir}",
    ])
    info = json.loads((output_dir / "eval_info.json").read_text())
    assert info["overall"]["n_episodes"] == 1
