"""A whole CPU-size IDAGC training step (batch 24, 64 px, 1 thread), the views in NCHW (main) vs converted to
channels-last at the stem (as before 76f43e4), alternating step by step.

    python train_step_layout.py DATASET_ROOT     # the CPU report's recording (repo id local/ur5hrc_report)
"""
import statistics
import sys
import time
from pathlib import Path

import torch

from idagc_bench.sizes import CPU
from lerobot_policy_idagc import IDAGCConfig
from lerobot_policy_idagc.encoders import vision

sys.path.insert(0, str(Path(__file__).resolve().parents[4] / "benchmarks"))
from policy_speed import dataset_data, policy_and_batch  # noqa: E402

torch.set_num_threads(1)
torch.manual_seed(0)
config = IDAGCConfig(device="cpu", **CPU.overrides["idagc"])
features, stats, raw = dataset_data(sys.argv[1], "local/ur5hrc_report", 24, config.action_delta_indices)
policy, _, batch = policy_and_batch(config, features, stats, raw)
opt = torch.optim.AdamW(policy.get_optim_params(), lr=1e-4)


def set_layout(channels_last):
    for m in policy.modules():
        if isinstance(m, vision.FiLMResNetEncoder):
            stem = m.stem
            if not hasattr(stem, "_orig"):
                stem._orig = stem.forward
            stem.forward = (lambda x, s=stem: s._orig(x.contiguous(memory_format=torch.channels_last))) if channels_last else stem._orig


def step():
    start = time.perf_counter()
    loss, _ = policy.forward(batch)
    opt.zero_grad()
    loss.backward()
    opt.step()
    return time.perf_counter() - start


policy.train()
times = {False: [], True: []}
for i in range(14):
    for cl in (False, True):
        set_layout(cl)
        t = step()
        if i >= 2:  # warm-up
            times[cl].append(t)
n, c = statistics.median(times[False]), statistics.median(times[True])
print(f"NCHW {n:.3f} s/step, channels-last {c:.3f} s/step, channels-last / NCHW {c / n:.2f}")
