"""LeRobot finds the plugin by its distribution name, in a fresh process, the way the CLIs do."""

import subprocess
import sys
import textwrap

DISCOVERY = textwrap.dedent("""
    import sys
    import draccus
    from lerobot.configs.train import TrainPipelineConfig
    from lerobot.datasets.lerobot_dataset import LeRobotDatasetMetadata
    from lerobot.policies.factory import make_policy, make_pre_post_processors
    from lerobot.utils.import_utils import register_third_party_plugins

    assert "lerobot_policy_idagc" not in sys.modules
    register_third_party_plugins()
    assert "lerobot_policy_idagc" in sys.modules, "plugin not discovered (distribution name must use underscores)"

    cfg = draccus.parse(TrainPipelineConfig, args=[
        "--policy.type=idagc", "--policy.device=cpu", "--policy.dim_model=32", "--policy.n_heads=2",
        "--policy.intent_dim=32", "--policy.intent_heads=2", "--policy.force_spectrogram=false",
        "--dataset.repo_id=local/idagc_synthetic", "--dataset.root=" + sys.argv[1],
    ])
    meta = LeRobotDatasetMetadata("local/idagc_synthetic", root=sys.argv[1])
    policy = make_policy(cfg.policy, ds_meta=meta)
    pre, post = make_pre_post_processors(cfg.policy, dataset_stats=meta.stats)
    print(type(cfg.policy).__name__, type(policy).__name__, [type(s).__name__ for s in pre.steps])
""")


def test_idagc_resolves_through_plugin_discovery(synthetic_dataset_root):
    result = subprocess.run([sys.executable, "-c", DISCOVERY, str(synthetic_dataset_root)],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    line = result.stdout.strip().splitlines()[-1]
    assert line.startswith("IDAGCConfig IDAGCPolicy")
    assert "TaskEmbeddingProcessorStep" in line and "NormalizerProcessorStep" in line
