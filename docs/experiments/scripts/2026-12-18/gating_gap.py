"""Issue 22 item 4: what gating the HIE with the mode head's prediction (as acting does) instead of the label
(as training does) changes, on test frames of trained checkpoints: the mode head's accuracy per true mode and
the behaviour-cloning loss under either gating. Training late with the prediction can at most close this gap."""
import json, sys
import numpy as np, torch
from lerobot.datasets.lerobot_dataset import LeRobotDataset
from lerobot.configs.policies import PreTrainedConfig
from lerobot.policies.factory import get_policy_class, make_pre_post_processors
from lerobot.utils.import_utils import register_third_party_plugins

root, split_path, ckpts = sys.argv[1], sys.argv[2], sys.argv[3:]
register_third_party_plugins()
split = json.load(open(split_path))
out = {}
for ckpt in ckpts:
    cfg = PreTrainedConfig.from_pretrained(ckpt); cfg.device = "cpu"
    policy = get_policy_class("idagc").from_pretrained(ckpt, config=cfg).eval()
    pre, _ = make_pre_post_processors(cfg, pretrained_path=ckpt)
    ds = LeRobotDataset("local/ur5hrc_report", root=root, episodes=split["test_episodes"],
                        delta_timestamps={"action": [i / 10 for i in range(cfg.chunk_size)]})
    loader = torch.utils.data.DataLoader(ds, batch_size=64, shuffle=True, generator=torch.Generator().manual_seed(0))
    bc = {"label": [], "predicted": []}
    modes, preds = [], []
    torch.manual_seed(0)
    with torch.no_grad():
        for i, batch in enumerate(loader):
            if i == 12:
                break
            for k in ds.meta.camera_keys:
                if batch[k].dtype == torch.uint8:
                    batch[k] = batch[k].float() / 255
            b = pre(batch)
            for gating, flag in (("label", True), ("predicted", False)):
                policy.config.extras.teacher_forced_mode_gating = flag
                _, info = policy.forward(b, reduction="none")
                bc[gating].append(info["bc"])
            net_out = policy.network(b)
            preds.append(net_out.mode_logits.argmax(-1)); modes.append(b["intent.mode"].long().reshape(-1))
    modes, preds = torch.cat(modes), torch.cat(preds)
    out[ckpt] = {"bc_label_gating": float(np.mean(bc["label"])), "bc_predicted_gating": float(np.mean(bc["predicted"])),
                 "mode_accuracy": float((modes == preds).float().mean()),
                 "accuracy_per_true_mode": {int(m): float((preds[modes == m] == m).float().mean()) for m in modes.unique()},
                 "frames": int(len(modes))}
    print(json.dumps({ckpt: out[ckpt]}), flush=True)
