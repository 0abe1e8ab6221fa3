"""How well can the policy's view encoder localise WritingAssist's goals, on episodes it never saw?

The policy's FiLM ResNet (stem + layer1 + layer2, spatial softmax, the CPU size's 32 keypoints), shared by the
front and wrist views, with the goal head's job alone: from the two views, where the phase takes the TCP
(`intent.goal`) relative to the EE, in the goal head's unit. No state, no text, no other loss: the error left
is what these views, this encoder and this many episodes allow.

usage: goal_probe.py ROOT REPO_ID OUT_JSON [--train-episodes N] [--steps S] [--resize PX] [--seed K]
  ROOT: a WritingAssist recording of 200 episodes (PNG frames); episodes 160-199 are held out, the first N
  (at most 160) train.
"""

import argparse
import json
import time
from pathlib import Path

import numpy as np
import torch
from torch import nn

from lerobot.datasets.lerobot_dataset import LeRobotDataset
from lerobot_policy_idagc.encoders.vision import FiLMResNetEncoder

CAMERAS = ("observation.images.front", "observation.images.wrist")
EE_XYZ = slice(7, 10)  # observation.state's ee_x, ee_y, ee_z
UNIT = 0.1  # metres per output unit, as the policy's goal head


HELD_OUT_FROM = 160


def load(root: str, repo_id: str, train_episodes: int):
    ds = LeRobotDataset(repo_id, root=root)
    data = ds.hf_dataset.with_format(None)
    keep = [i for i, (m, e) in enumerate(zip(data["intent.goal_mask"], data["episode_index"]))
            if np.ravel(m)[0] > 0.5 and (e < train_episodes or e >= HELD_OUT_FROM)]
    cols = {k: [] for k in (*CAMERAS, "goal", "ee", "episode", "text")}
    tasks = ds.meta.tasks.index.tolist() if hasattr(ds.meta.tasks, "index") else None
    for start in range(0, len(keep), 512):
        rows = ds.hf_dataset.select(keep[start:start + 512])
        batch = rows[:]
        for cam in CAMERAS:
            cols[cam].append(torch.stack([(img * 255).round().to(torch.uint8) for img in batch[cam]]))
        cols["goal"].append(torch.stack(batch["intent.goal"]).float())
        cols["ee"].append(torch.stack(batch["observation.state"])[:, EE_XYZ].float())
        cols["episode"].append(torch.stack(batch["episode_index"]).long().flatten())
        cols["text"].append(torch.stack(batch["task_index"]).long().flatten())
    out = {k: torch.cat(v) for k, v in cols.items()}
    out["tasks"] = tasks
    return out


class Probe(nn.Module):
    def __init__(self, resize: int | None):
        super().__init__()
        self.encoder = FiLMResNetEncoder(out_dim=128, cond_dim=128, num_keypoints=32, image_resize=resize,
                                         film=False)
        self.head = nn.Sequential(nn.Linear(2 * 128, 256), nn.GELU(), nn.Linear(256, 3))

    def forward(self, views: list[torch.Tensor]) -> torch.Tensor:
        tokens = [self.encoder(v.float() / 255.0, None) for v in views]
        return self.head(torch.cat(tokens, dim=-1))


def errors_mm(model, data, index, batch=256):
    model.eval()
    out = []
    with torch.no_grad():
        for s in range(0, len(index), batch):
            i = index[s:s + batch]
            pred = model([data[c][i] for c in CAMERAS]) * UNIT
            target = data["goal"][i] - data["ee"][i]
            out.append((pred - target).norm(dim=-1) * 1000)
    model.train()
    return torch.cat(out)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("root")
    p.add_argument("repo_id")
    p.add_argument("out_json")
    p.add_argument("--train-episodes", type=int, default=HELD_OUT_FROM)
    p.add_argument("--steps", type=int, default=3000)
    p.add_argument("--resize", type=int, default=None)
    p.add_argument("--seed", type=int, default=1000)
    p.add_argument("--batch", type=int, default=24)
    args = p.parse_args()
    torch.manual_seed(args.seed)
    assert args.train_episodes <= HELD_OUT_FROM
    data = load(args.root, args.repo_id, args.train_episodes)
    held = data["episode"] >= HELD_OUT_FROM
    train_idx = torch.nonzero(~held).flatten()
    test_idx = torch.nonzero(held).flatten()
    print(f"frames: train {len(train_idx)} ({args.train_episodes} episodes), held out {len(test_idx)}", flush=True)
    model = Probe(args.resize)
    opt = torch.optim.AdamW(model.parameters(), lr=3e-4, weight_decay=1e-4)
    curve = []
    t0 = time.time()
    gen = torch.Generator().manual_seed(args.seed)
    for step in range(1, args.steps + 1):
        i = train_idx[torch.randint(len(train_idx), (args.batch,), generator=gen)]
        pred = model([data[c][i] for c in CAMERAS])
        target = (data["goal"][i] - data["ee"][i]) / UNIT
        loss = nn.functional.mse_loss(pred, target)
        opt.zero_grad()
        loss.backward()
        opt.step()
        if step % 500 == 0 or step == args.steps:
            sub = train_idx[torch.randperm(len(train_idx), generator=gen)[:len(test_idx)]]
            tr, te = errors_mm(model, data, sub), errors_mm(model, data, test_idx)
            curve.append(dict(step=step, train_mm=tr.mean().item(), heldout_mm=te.mean().item(),
                              heldout_median_mm=te.median().item(), heldout_within_10mm=(te <= 10).float().mean().item(),
                              seconds=round(time.time() - t0)))
            print(json.dumps(curve[-1]), flush=True)
    te = errors_mm(model, data, test_idx)
    by_text = {}
    for t in data["text"][test_idx].unique().tolist():
        m = data["text"][test_idx] == t
        by_text[str(t)] = dict(frames=int(m.sum()), heldout_mm=te[m].mean().item())
    result = dict(args=vars(args), curve=curve, by_task_index=by_text, tasks=data["tasks"])
    Path(args.out_json).write_text(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
