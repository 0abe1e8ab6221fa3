"""IDAGC trains with 2 processes on CPU through accelerate (LeRobot's multi-process path), and the checkpoint loads."""

import json
import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

import torch

BIN = Path(sys.executable).parent


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _launch(args: list[str], env: dict, timeout: float) -> tuple[int | None, str]:
    """(exit code, output) of a run in its own process group; (None, output) once it ran past `timeout`, with
    the whole group killed, so that no rank outlives the test."""
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env,
                            start_new_session=True)
    try:
        output = proc.communicate(timeout=timeout)[0]
        return proc.returncode, output
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        return None, proc.communicate()[0]


def test_two_process_training_on_cpu(recorded_dataset, tiny_train_flags, tmp_path):
    repo_id, root = recorded_dataset
    env = {**os.environ, "OMP_NUM_THREADS": "1", "HF_HUB_OFFLINE": "1", "MUJOCO_GL": "egl"}
    for attempt in range(2):
        output_dir = tmp_path / f"run{attempt}"
        # `--cpu --num_processes 2` would silently start one process; --multi_gpu makes accelerate use torchrun,
        # and LeRobot's Accelerator(cpu=True) (from --policy.device=cpu) then runs gloo on the CPU.
        args = [
            str(BIN / "accelerate"), "launch", "--multi_gpu", "--num_processes=2", "--num_machines=1",
            "--mixed_precision=no", "--dynamo_backend=no", f"--main_process_port={_free_port()}",
            str(BIN / "lerobot-train"), "--policy.type=idagc", f"--dataset.repo_id={repo_id}", f"--dataset.root={root}",
            f"--output_dir={output_dir}", "--policy.push_to_hub=false", "--num_workers=0", "--batch_size=2",
            "--steps=4", "--save_freq=4", "--log_freq=2", "--wandb.enable=false", *tiny_train_flags,
        ]
        returncode, log = _launch(args, env, timeout=240)
        step_file = output_dir / "checkpoints" / "000004" / "training_state" / "training_step.json"
        saved = step_file.is_file()
        # torch's gloo process group can deadlock at exit after the last checkpoint (its destructor joins a
        # worker thread that waits for the GIL, pytorch#56297): one more run tells that from a hang of ours.
        if returncode is None and saved and attempt == 0:
            continue
        break
    assert returncode == 0, f"exit {returncode} (None: killed after 240 s, checkpoint saved: {saved})\n{log[-4000:]}"
    assert "Effective batch size: 2 x 2 = 4" in log, "the effective batch must count both processes"
    model_dir = output_dir / "checkpoints" / "last" / "pretrained_model"
    state = json.loads(step_file.read_text())
    assert state["step"] == 4

    from lerobot_policy_idagc import IDAGCPolicy

    policy = IDAGCPolicy.from_pretrained(model_dir)
    assert all(torch.isfinite(p).all() for p in policy.parameters())
