"""The report's ACT row trains its ResNet's normalisation and evaluates with LeRobot's own ACT."""

import subprocess
import sys
from pathlib import Path

import torch
from safetensors.torch import load_file

BIN = Path(sys.executable).parent


def test_act_from_scratch_trains_batchnorm_and_stock_lerobot_runs_the_checkpoint(recorded_dataset, tmp_path,
                                                                                  monkeypatch):
    repo_id, root = recorded_dataset
    output_dir = tmp_path / "act"
    subprocess.run([
        str(BIN / "idagc-train-act"), "--policy.type=act", f"--dataset.repo_id={repo_id}", f"--dataset.root={root}",
        "--policy.pretrained_backbone_weights=null", "--policy.push_to_hub=false", "--policy.device=cpu",
        "--policy.chunk_size=10", "--policy.n_action_steps=1", "--policy.dim_model=64",
        "--policy.dim_feedforward=128", "--num_workers=0", "--batch_size=2", "--steps=2", "--save_freq=2",
        "--log_freq=1", "--wandb.enable=false", f"--output_dir={output_dir}",
    ], check=True, capture_output=True)
    checkpoint = output_dir / "checkpoints" / "last" / "pretrained_model"
    weights = load_file(checkpoint / "model.safetensors")
    assert weights["model.backbone.bn1.running_var"].ne(1).any(), "the statistics were tracked"
    assert weights["model.backbone.bn1.weight"].ne(1).any(), "and the affine trained"

    from lerobot.policies.act import modeling_act

    stock = modeling_act.ACTPolicy.from_pretrained(checkpoint).eval()
    assert type(stock.model.backbone.bn1).__name__ == "FrozenBatchNorm2d"
    monkeypatch.setattr(modeling_act, "FrozenBatchNorm2d", torch.nn.BatchNorm2d)
    trained = modeling_act.ACTPolicy.from_pretrained(checkpoint).eval()
    assert isinstance(trained.model.backbone.bn1, torch.nn.BatchNorm2d)
    images = torch.rand(2, 3, 32, 32, generator=torch.Generator().manual_seed(0))
    with torch.no_grad():
        torch.testing.assert_close(stock.model.backbone(images)["feature_map"],
                                   trained.model.backbone(images)["feature_map"])


def test_the_report_and_the_libero_table_train_act_through_it_and_the_rest_with_lerobot_train(tmp_path):
    from idagc_bench.libero import table1
    from idagc_bench.sizes import METHODS, train_command

    assert train_command("ACT") == "idagc-train-act"
    assert {train_command(m) for m in METHODS if m != "ACT"} == {"lerobot-train"}
    commands = {row: table1.train_command(row, "libero_90", table1.CPU, tmp_path, tmp_path / row, 1000)[0]
                for row in table1.ROWS}
    assert Path(commands["ACT"]).name == "idagc-train-act"
    assert {Path(c).name for row, c in commands.items() if row != "ACT"} == {"lerobot-train"}
