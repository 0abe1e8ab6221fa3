"""A refactoring guard: on a fixed batch and seed, the losses and the acted actions equal the recorded ones.

The expected numbers were produced by this test's `measure` on the code before the restructuring into
policy, simulator and bench (8980e01); a change that alters them changes behaviour, and must say so and
re-record them in a commit of its own.
"""

import pytest
import torch

EXPECTED_LOSSES = {'bc': 0.672301, 'kl': 0.67758, 'recon': 9.833529, 'mode_ce': 1.109281}
# Three env steps acted as the mode head decides, then three more with its bias forcing physical interaction
# (the intent set-point, compliance and the newest chunk).
EXPECTED_ACTIONS = [
    [1.71315, 0.40401, -1.15014, 3.42671, -0.08934, 3.64306, -0.00072],
    [1.08528, 0.12665, 0.22327, -0.133, 0.0019, 1.26496, -0.0578],
    [0.5674, 0.54064, 0.03629, 1.57238, -0.07259, -5.63644, -0.0517],
    [1.71315, 0.40401, -1.15014, 3.42671, -0.08934, 3.64306, -0.00072],
    [0.95732, 0.11382, 1.91116, 2.79438, -0.10065, 1.08284, 0.01162],
    [-1.06947, 0.66291, -0.44948, 8.13392, -0.10651, 2.68868, 0.02186],
]


def act(policy, preprocessor, batch, steps: range) -> list[list[float]]:
    policy.reset()
    actions = []
    for step in steps:
        observation = {k: v[step:step + 1] for k, v in batch.items()
                       if k.startswith("observation.") and isinstance(v, torch.Tensor)}
        observation["task"] = [batch["task"][step]]
        actions.append(policy.select_action(preprocessor(observation))[0].tolist())
    return actions


def measure(build_tiny_policy, load_training_batch, root) -> tuple[dict, list]:
    torch.manual_seed(0)
    policy, preprocessor, _, _ = build_tiny_policy(root)
    batch, _ = load_training_batch(root, policy.config, batch_size=4, seed=0)
    policy.train()
    torch.manual_seed(1)
    _, info = policy.forward(preprocessor(batch))
    losses = {k: info[k] for k in ("bc", "kl", "recon", "mode_ce")}
    actions = act(policy, preprocessor, batch, range(3))
    with torch.no_grad():
        policy.network.mode_head.mlp[-1].bias.copy_(torch.tensor([0.0, 0.0, 100.0]))
    actions += act(policy, preprocessor, batch, range(3))
    return losses, actions


def test_losses_and_actions_equal_the_recorded_ones(build_tiny_policy, load_training_batch, synthetic_dataset_root):
    losses, actions = measure(build_tiny_policy, load_training_batch, synthetic_dataset_root)
    print("GOLDEN", {k: round(v, 6) for k, v in losses.items()}, [[round(a, 5) for a in row] for row in actions])
    assert losses == pytest.approx(EXPECTED_LOSSES, abs=2e-5)
    assert actions == [pytest.approx(row, abs=2e-4) for row in EXPECTED_ACTIONS]
