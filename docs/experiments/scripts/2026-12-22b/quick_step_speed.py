"""Seconds per training step of the quick-size IDAGC (forward, backward, AdamW, the EMA update) on one
batch of 16 frames, 2 threads, with whichever policy code PYTHONPATH names: run it once per worktree,
alternating, to compare commits side by side.

    PYTHONPATH=W:W/envs:W/bench python quick_step_speed.py DATASET_ROOT
"""
import statistics
import sys
import time
from pathlib import Path

import torch

import lerobot_policy_idagc
from idagc_bench.sizes import QUICK
from lerobot_policy_idagc import IDAGCConfig

sys.path.insert(0, str(Path(__file__).resolve().parents[4] / "benchmarks"))
from policy_speed import dataset_data, policy_and_batch  # noqa: E402

torch.set_num_threads(2)
torch.manual_seed(0)
config = IDAGCConfig(device="cpu", **QUICK.overrides["idagc"])
features, stats, raw = dataset_data(sys.argv[1], "local/ur5hrc_report", 16, config.action_delta_indices)
policy, _, batch = policy_and_batch(config, features, stats, raw)
opt = torch.optim.AdamW(policy.get_optim_params(), lr=1e-3)
policy.train()
times = []
for i in range(25):
    start = time.perf_counter()
    loss, _ = policy.forward(batch)
    opt.zero_grad()
    loss.backward()
    opt.step()
    if hasattr(policy, "update"):  # the EMA, where the commit has one
        policy.update()
    if i >= 5:  # warm-up
        times.append(time.perf_counter() - start)
print(lerobot_policy_idagc.__file__, f"{statistics.median(times):.3f} s/step")
