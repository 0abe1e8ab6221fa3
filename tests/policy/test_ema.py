"""The moving average of the weights: lerobot-train's policy.update() moves it, it acts, checkpoints keep it,
and `extras.ema_decay=null` acts with the raw weights of the same checkpoint."""

import dataclasses

import torch

from lerobot_policy_idagc import IDAGCPolicy


def _train(policy, batch, steps: int):
    optimizer = torch.optim.AdamW(policy.get_optim_params(), lr=1e-2)
    policy.train()
    for _ in range(steps):
        loss, _ = policy.forward(batch)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        policy.update()  # what lerobot-train calls after each optimizer step


def test_the_average_follows_the_weights_acts_and_is_saved(synthetic_dataset_root, build_tiny_policy,
                                                           load_training_batch, tmp_path):
    torch.manual_seed(0)
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root, extras={"ema_decay": 0.9})
    batch = pre(load_training_batch(synthetic_dataset_root, policy.config)[0])
    initial = policy.network.action_head.mlp[-1].weight.detach().clone()
    assert policy.acting_network is policy.network  # no update yet: the raw weights act
    assert not any(p.requires_grad for p in policy.weight_average.parameters())
    _train(policy, batch, 5)
    assert policy.weight_average.updates.item() == 5 and policy.acting_network is policy.weight_average.network
    raw = policy.network.action_head.mlp[-1].weight.detach()
    average = policy.weight_average.network.action_head.mlp[-1].weight.detach()
    assert (average - raw).abs().max() > 1e-5 and (average - initial).abs().max() > 1e-5
    # The average lies between the start and the end of the trajectory, closer to the end at decay 0.9.
    assert (average - raw).norm() < (initial - raw).norm()

    policy.save_pretrained(tmp_path)
    loaded = IDAGCPolicy.from_pretrained(tmp_path)
    torch.testing.assert_close(loaded.acting_network.action_head.mlp[-1].weight, average, rtol=0, atol=0)
    raw_config = dataclasses.replace(policy.config, extras=dataclasses.replace(policy.config.extras, ema_decay=None))
    raw_loaded = IDAGCPolicy.from_pretrained(tmp_path, config=raw_config)
    assert raw_loaded.weight_average is None
    torch.testing.assert_close(raw_loaded.acting_network.action_head.mlp[-1].weight, raw, rtol=0, atol=0)
