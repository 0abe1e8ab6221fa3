"""Can the policy's view encoder find PHRIObstacle's goal B in a 64 px front image when told to? Train the
FiLM ResNet (no FiLM, fresh weights) with a linear head to regress B (the episode's last EE position) from the
front view alone, on the split's train episodes; score on its test and held-out-profile episodes. Two
feature-map sizes: the policy's (stem with max-pool: 8 x 8 at 64 px) and one without the max-pool (16 x 16).

    python goal_localisation_probe.py OUT STEPS   # OUT: the report's --out (data/, split.json)
"""
import sys
import time
from pathlib import Path

import numpy as np
import torch
from torch import nn

from goal_frames import goal_frames
from lerobot_policy_idagc.encoders.vision import FiLMResNetEncoder

torch.set_num_threads(1)
out, steps = Path(sys.argv[1]), int(sys.argv[2])
data, split = goal_frames(out)


def front_views(index, goal):
    return (torch.stack([data[i]["observation.images.front"] for i in index]),
            torch.tensor(goal, dtype=torch.float32))


train_x, train_b = front_views(*split["train"])
test_x, test_b = front_views(*split["test"])
mu, sd = train_b.mean(0), train_b.std(0)
print(f"{len(train_x)} train / {len(test_x)} test frames; the mean B's error "
      f"{(100 * (test_b - mu).abs().mean(0)).numpy().round(1)} cm (x, y, z)", flush=True)
for name, keep_maxpool in (("8 x 8 (the policy's)", True), ("16 x 16 (no max-pool)", False)):
    torch.manual_seed(0)
    encoder = FiLMResNetEncoder(out_dim=128, cond_dim=1, num_keypoints=32, film=False)
    if not keep_maxpool:
        encoder.stem = encoder.stem[:3]
    head = nn.Linear(128, 3)
    params = [*encoder.parameters(), *head.parameters()]
    optimizer = torch.optim.AdamW(params, lr=3e-4)
    rng, started = np.random.default_rng(0), time.time()
    for step in range(steps):
        i = torch.as_tensor(rng.integers(len(train_x), size=32))
        loss = ((head(encoder(train_x[i], None)) - (train_b[i] - mu) / sd) ** 2).mean()
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    with torch.no_grad():
        pred = torch.cat([head(encoder(test_x[j:j + 128], None)) for j in range(0, len(test_x), 128)]) * sd + mu
        fit = torch.cat([head(encoder(train_x[j:j + 128], None)) for j in range(0, len(train_x), 128)]) * sd + mu
    err, fit_err = (pred - test_b).abs(), (fit - train_b).abs()
    print(f"{name}: {steps} steps in {time.time() - started:.0f} s, mean |error| test "
          f"{(100 * err.mean(0)).numpy().round(1)} cm, train {(100 * fit_err.mean(0)).numpy().round(1)} cm, test within "
          f"3 cm {100 * (err.norm(dim=1) < 0.03).float().mean():.0f} %", flush=True)
