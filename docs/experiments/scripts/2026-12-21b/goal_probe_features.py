"""Do the trained view tokens hold PHRIObstacle's goal B? A ridge probe from each token kind to B (the episode's
last EE position: the expert ends and settles there), fit on the split's train episodes, scored on its test and
held-out-profile episodes.

    python goal_probe_features.py CHECKPOINT OUT [--untrained]   # OUT: the report's --out (data/, split.json)

--untrained: the checkpoint's architecture with freshly initialised weights (torch seed 0), for comparison.
"""
import sys
from pathlib import Path

import numpy as np
import torch
from lerobot.processor import PolicyProcessorPipeline
from torch.utils.data import DataLoader, Subset

from goal_frames import goal_frames
from lerobot_policy_idagc.modeling_idagc import IDAGCPolicy

torch.set_num_threads(1)
checkpoint, out = sys.argv[1], Path(sys.argv[2])
policy = IDAGCPolicy.from_pretrained(checkpoint).eval()
if "--untrained" in sys.argv:
    torch.manual_seed(0)
    policy = IDAGCPolicy(policy.config).eval()
pre = PolicyProcessorPipeline.from_pretrained(checkpoint, config_filename="policy_preprocessor.json")
data, split = goal_frames(out)


@torch.no_grad()
def tokens(index):
    names = ["task", "front", "wrist", "state", "force"]
    kept = {n: [] for n in names}
    for batch in DataLoader(Subset(data, index), batch_size=64):
        t = policy.acting_network.encode_observation(pre(batch))
        for i, n in enumerate(names[: t.shape[1]]):
            kept[n].append(t[:, i].numpy())
    return {n: np.concatenate(v) for n, v in kept.items() if v}


def ridge(x, y, lam=1e-2):
    mu, sd = x.mean(0), x.std(0) + 1e-6
    xs = np.c_[(x - mu) / sd, np.ones(len(x))]
    w = np.linalg.solve(xs.T @ xs + lam * len(x) * np.eye(xs.shape[1]), xs.T @ y)
    return lambda z: np.c_[(z - mu) / sd, np.ones(len(z))] @ w


(train_i, train_b), (test_i, test_b) = split["train"], split["test"]
print(f"{len(train_i)} train frames, {len(test_i)} test frames")
tr, te = tokens(train_i), tokens(test_i)
print(f"the mean B: error {(100 * np.abs(test_b - train_b.mean(0)).mean(0)).round(1)} cm (x, y, z)")
for inputs in (["front"], ["wrist"], ["front", "wrist"], ["state"], ["front", "wrist", "state"]):
    f = ridge(np.concatenate([tr[n] for n in inputs], 1), train_b)
    err = np.abs(f(np.concatenate([te[n] for n in inputs], 1)) - test_b)
    fit = np.abs(f(np.concatenate([tr[n] for n in inputs], 1)) - train_b)
    print(f"{'+'.join(inputs):20s} mean |error| test {(100 * err.mean(0)).round(1)} cm, train {(100 * fit.mean(0)).round(1)} cm, "
          f"test within 3 cm {100 * (np.linalg.norm(err, axis=1) < 0.03).mean():.0f} %", flush=True)
