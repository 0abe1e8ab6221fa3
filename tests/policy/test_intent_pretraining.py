"""`extras.intent_pretrain_steps`: the first optimizer steps train the HIE alone, then the whole policy; the
count of steps is saved, so a resumed run does not pre-train again."""

import pytest
import torch

from lerobot_policy_idagc import IDAGCPolicy


def _step(policy, optimizer, batch) -> dict:
    loss, info = policy.forward(batch)
    optimizer.zero_grad()
    loss.backward()
    optimizer.step()
    policy.update()  # what lerobot-train calls after each optimizer step
    return info, loss.item()


def _intent_loss(policy, info) -> float:
    cfg = policy.config
    return cfg.alpha * max(info["kl"], cfg.kl_free_bits) + cfg.beta * info["recon"]


def test_the_hie_trains_alone_first_then_everything(synthetic_dataset_root, build_tiny_policy, load_training_batch,
                                                    tmp_path):
    torch.manual_seed(0)
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root, extras={"intent_pretrain_steps": 2,
                                                                          "ema_decay": None})
    batch = pre(load_training_batch(synthetic_dataset_root, policy.config)[0])
    head = policy.network.action_head.mlp[-1].weight
    optimizer = torch.optim.AdamW(policy.get_optim_params(), lr=1e-2)
    policy.train()
    before = head.detach().clone()
    for _ in range(2):
        info, loss = _step(policy, optimizer, batch)
        # The HIE's loss alone: at least alpha * max(mean KL, free bits) + beta * recon (the clamp is per
        # sample, so its mean can only be larger), and below that plus the behaviour cloning left out.
        assert info["bc"] > 0 and _intent_loss(policy, info) - 1e-5 <= loss < info["bc"] + _intent_loss(policy, info)
    assert torch.equal(head, before)  # the action head got no gradient while the HIE pre-trained
    info, loss = _step(policy, optimizer, batch)
    assert not torch.equal(head, before)
    assert loss >= policy.config.gamma * info["bc"] + policy.config.alpha * policy.config.kl_free_bits

    policy.save_pretrained(tmp_path)
    assert IDAGCPolicy.from_pretrained(tmp_path).optimizer_steps.item() == 3


def test_pretraining_needs_the_hie(build_tiny_policy, synthetic_dataset_root):
    with pytest.raises(ValueError, match="intent_pretrain_steps"):
        build_tiny_policy(synthetic_dataset_root, use_intent=False, acting={"intent_setpoint_lookahead_s": None},
                          extras={"intent_pretrain_steps": 5, "use_track_token": False})
