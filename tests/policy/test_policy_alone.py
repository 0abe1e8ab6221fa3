"""The policy distribution is a policy alone: it trains with `lerobot-train` where the simulator and the
bench cannot be imported, and nothing in it imports them."""

import ast
import subprocess
import sys
import tomllib
from pathlib import Path

import lerobot_policy_idagc

PACKAGE = Path(lerobot_policy_idagc.__file__).parent
ROOT = PACKAGE.parent
FORBIDDEN = ("lerobot_env_ur5hrc", "idagc_bench")

BLOCKED_TRAIN = f"""
import sys

class NotInstalled:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {FORBIDDEN!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}} (blocked: the policy must train alone)")

sys.meta_path.insert(0, NotInstalled())
from lerobot.scripts.lerobot_train import main
sys.argv = ["lerobot-train", *sys.argv[1:]]
main()
assert not {{m.split(".")[0] for m in sys.modules}} & set({FORBIDDEN!r})
print("TRAINED ALONE")
"""


def test_lerobot_train_trains_idagc_where_the_simulator_and_bench_cannot_be_imported(
        synthetic_dataset_root, tiny_train_flags, tmp_path):
    output_dir = tmp_path / "run"
    args = [sys.executable, "-c", BLOCKED_TRAIN, "--policy.type=idagc", "--dataset.repo_id=local/idagc_synthetic",
            f"--dataset.root={synthetic_dataset_root}", f"--output_dir={output_dir}", "--policy.push_to_hub=false",
            "--num_workers=0", "--batch_size=4", "--steps=4", "--save_freq=4", "--wandb.enable=false",
            *tiny_train_flags]
    result = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-4000:]
    assert "TRAINED ALONE" in result.stdout
    assert "blocked: the policy must train alone" in result.stderr  # LeRobot's plugin discovery tried the simulator
    assert (output_dir / "checkpoints" / "000004" / "pretrained_model" / "model.safetensors").is_file()


def test_no_policy_module_imports_the_simulator_or_the_bench():
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            assert not [n for n in names if n.split(".")[0] in FORBIDDEN], f"{path.name} imports {names}"


def test_the_policy_distribution_depends_on_neither_the_simulator_nor_plotting():
    dependencies = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    names = " ".join(dependencies)
    assert "lerobot_env_ur5hrc" not in names and "idagc_bench" not in names and "matplotlib" not in names
