"""Issue 22 item 1: behaviour-cloning loss on test frames with the trunk's Z from the posterior (as the old
training fed it) against the prior's mean (as acting feeds it)."""
import json, sys
import numpy as np, torch
from lerobot.datasets.lerobot_dataset import LeRobotDataset
from lerobot.configs.policies import PreTrainedConfig
from lerobot.policies.factory import get_policy_class, make_pre_post_processors
from lerobot.utils.import_utils import register_third_party_plugins

ckpt, split_path = sys.argv[1], sys.argv[2]
register_third_party_plugins()
cfg = PreTrainedConfig.from_pretrained(ckpt); cfg.device = "cpu"
policy = get_policy_class("idagc").from_pretrained(ckpt, config=cfg).eval()
pre, _ = make_pre_post_processors(cfg, pretrained_path=ckpt)
split = json.load(open(split_path))
ds = LeRobotDataset("local/ur5hrc_report", root="/tmp/ab/base/data", episodes=split["test_episodes"],
                    delta_timestamps={"action": [i / 10 for i in range(cfg.chunk_size)]})
loader = torch.utils.data.DataLoader(ds, batch_size=64, shuffle=True, generator=torch.Generator().manual_seed(0))
res = {"prior_mean": [], "posterior_sample": []}
torch.manual_seed(0)
with torch.no_grad():
    for i, batch in enumerate(loader):
        if i == 12: break
        for k in ds.meta.camera_keys:
            if batch[k].dtype == torch.uint8: batch[k] = batch[k].float() / 255
        b = pre(batch)
        policy.eval()
        res["prior_mean"].append(policy.forward(b)[1]["bc"])
        intent = getattr(policy.network, "intent")
        intent.training = True  # the HIE's own rule: with a label in training, Z ~ q(Z|X,Y); dropout stays off
        res["posterior_sample"].append(policy.forward(b)[1]["bc"])
        intent.training = False
print(json.dumps({k: float(np.mean(v)) for k, v in res.items()} | {"batches": len(res["prior_mean"]), "frames": 64 * len(res["prior_mean"])}))
