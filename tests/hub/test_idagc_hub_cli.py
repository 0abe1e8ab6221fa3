"""The real CLIs against the fake hub: `ur5hrc-record --push-to-hub`, then `lerobot-train` with IDAGC
training from that hub dataset and pushing the policy, loaded back with identical actions; and a
policy push the hub refuses (500) after training."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import torch
from huggingface_hub import HfApi, hf_hub_download, snapshot_download

BIN = Path(sys.executable).parent
PUSHED_FILES = {
    "config.json", "model.safetensors", "train_config.json", "README.md",
    "policy_preprocessor.json", "policy_postprocessor.json",
}


def _lerobot_train(hub, flags: list[str], dataset_args: list[str], output_dir: Path, repo_id: str, steps: int,
                   extra=()):
    args = [
        str(BIN / "lerobot-train"), "--policy.type=idagc", *dataset_args, f"--output_dir={output_dir}",
        "--policy.push_to_hub=true", f"--policy.repo_id={repo_id}", "--num_workers=0", "--batch_size=4",
        f"--steps={steps}", f"--save_freq={steps}", "--log_freq=5", "--wandb.enable=false",
        *flags, *extra,
    ]
    return subprocess.run(args, capture_output=True, text=True, timeout=400, env=hub.subprocess_env())


def _first_frames(repo_id: str, root: Path, n: int) -> dict:
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    dataset = LeRobotDataset(repo_id, root=root)
    frames = [dataset[i] for i in range(n)]
    batch = {k: torch.stack([f[k] for f in frames]) for k, v in frames[0].items() if isinstance(v, torch.Tensor)}
    batch["task"] = [f["task"] for f in frames]
    return batch


def _action_chunks(policy_path, batch: dict) -> torch.Tensor:
    from lerobot.policies.factory import get_policy_class, make_pre_post_processors

    import lerobot_policy_idagc  # noqa: F401  (registers the `idagc` type outside the CLIs)

    policy = get_policy_class("idagc").from_pretrained(policy_path)
    preprocessor, postprocessor = make_pre_post_processors(policy.config, pretrained_path=str(policy_path))
    with torch.no_grad():
        return postprocessor(policy.predict_action_chunk(preprocessor(dict(batch))))


@pytest.fixture
def hub_dataset(hub, tmp_path):
    """Two simulator episodes recorded and pushed by the recorder CLI itself (`ur5hrc-record --push-to-hub`)."""
    repo_id, root = "user/ur5hrc_hub", tmp_path / "recorded"
    args = [
        str(BIN / "ur5hrc-record"), "--task", "PHRIObstacle-v0", "RemoteHandover-v0", "--episodes=2",
        f"--root={root}", f"--repo-id={repo_id}", "--human-profile=mixed", "--image-size=32", "--no-video",
        "--push-to-hub",
    ]
    result = subprocess.run(args, capture_output=True, text=True, timeout=300, env=hub.subprocess_env())
    assert result.returncode == 0, result.stderr[-4000:]
    return repo_id, root


def test_train_from_hub_dataset_push_policy_and_load_it_back_with_identical_actions(hub, hub_dataset, tmp_path,
                                                                                   tiny_train_flags):
    repo_id, local_root = hub_dataset
    output_dir = tmp_path / "run"

    result = _lerobot_train(
        hub, tiny_train_flags, [f"--dataset.repo_id={repo_id}"], output_dir, "user/idagc_tiny", steps=4,
        extra=["--save_checkpoint_to_hub=true"],
    )

    assert result.returncode == 0, result.stderr[-4000:]
    # No --dataset.root: the data came from the hub into the (fresh) LeRobot cache.
    assert any(f"GET /api/datasets/{repo_id}/refs" in line for line in hub.server.request_log)
    assert any(line.startswith(f"GET /datasets/{repo_id}/resolve/") for line in hub.server.request_log)
    api = HfApi()
    pushed = set(api.list_repo_files("user/idagc_tiny"))
    assert PUSHED_FILES <= pushed, sorted(pushed)
    # --save_checkpoint_to_hub: the step's checkpoint (with training state) under checkpoints/, tagged by step.
    assert {"checkpoints/000004/pretrained_model/model.safetensors",
            "checkpoints/000004/training_state/training_step.json"} <= pushed, sorted(pushed)
    assert [t.name for t in api.list_repo_refs("user/idagc_tiny").tags] == ["000004"]
    local_model = output_dir / "checkpoints" / "last" / "pretrained_model"
    hub_copy = Path(snapshot_download("user/idagc_tiny", cache_dir=tmp_path / "cache"))
    assert (hub_copy / "model.safetensors").read_bytes() == (local_model / "model.safetensors").read_bytes()
    card = (hub_copy / "README.md").read_text()
    assert "# IDAGC policy: user/idagc_tiny" in card and repo_id in card
    assert "human intent encoder" in card and "`observation.force`" in card and "lerobot-eval --policy.path=user/idagc_tiny" in card
    dataset_card = Path(hf_hub_download(repo_id, "README.md", repo_type="dataset", cache_dir=tmp_path / "cache"))
    assert "PHRIObstacle-v0" in dataset_card.read_text()  # the recorder's card went up with the data

    batch = _first_frames(repo_id, local_root, n=3)
    from_hub = _action_chunks("user/idagc_tiny", batch)
    torch.testing.assert_close(from_hub, _action_chunks(local_model, batch), rtol=0, atol=0)
    assert from_hub.shape[0] == 3 and from_hub.shape[-1] == 7 and torch.isfinite(from_hub).all()

    # lerobot-eval loads the pushed policy by its hub id and runs it in the simulator.
    eval_dir = tmp_path / "eval"
    seen_before = len(hub.server.request_log)
    evaluated = subprocess.run([
        str(BIN / "lerobot-eval"), "--policy.path=user/idagc_tiny", "--env.type=ur5_hrc",
        "--env.task=PHRIObstacle-v0", "--env.image_size=32", "--env.episode_length=3", "--eval.n_episodes=1",
        "--eval.batch_size=1", "--eval.use_async_envs=false", "--policy.device=cpu", f"--output_dir={eval_dir}",
    ], capture_output=True, text=True, timeout=300, env=hub.subprocess_env())
    assert evaluated.returncode == 0, evaluated.stderr[-4000:]
    assert (eval_dir / "eval_info.json").is_file()
    assert any("user/idagc_tiny" in line for line in hub.server.request_log[seen_before:])


def test_a_push_refused_with_500_fails_clearly_and_keeps_the_local_checkpoint(hub, recorded_dataset, tmp_path,
                                                                             tiny_train_flags):
    repo_id, root = recorded_dataset
    hub.server.fail_commits = True
    output_dir = tmp_path / "run"

    result = _lerobot_train(hub, tiny_train_flags, [f"--dataset.repo_id={repo_id}", f"--dataset.root={root}"],
                            output_dir, "user/refused", steps=2)

    assert result.returncode != 0
    assert "500" in result.stderr and "HfHubHTTPError" in result.stderr
    # The error names the intact local checkpoint and how to retry the upload.
    assert f"saved locally in {output_dir / 'checkpoints' / 'last' / 'pretrained_model'}" in result.stderr
    assert "hf upload user/refused" in result.stderr
    assert hub.token not in result.stdout + result.stderr
    local_model = output_dir / "checkpoints" / "last" / "pretrained_model"
    for name in ("config.json", "model.safetensors", "train_config.json", "policy_preprocessor.json"):
        assert (local_model / name).is_file(), name
    batch = _first_frames(repo_id, root, n=2)
    assert torch.isfinite(_action_chunks(local_model, batch)).all()  # the checkpoint still loads and acts
    assert HfApi().list_repo_files("user/refused") == [".gitattributes"]  # nothing half-pushed
