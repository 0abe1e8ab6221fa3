"""A refactoring guard: on a fixed batch and seed, the losses and the acted actions equal the recorded ones.

The expected numbers are this test's `measure` output. The restructuring into policy, simulator and bench
left those of 8980e01 unchanged; they were re-recorded when the trunk began to read the prior's Z in
training and the HIE the human's force in the base frame (the BC and KL losses, and the Z-dependent action
dimensions, moved). A change that alters them changes behaviour, and must say so and re-record them.
"""

import pytest
import torch

EXPECTED_LOSSES = {'bc': 0.668442, 'kl': 0.643423, 'recon': 9.833529, 'mode_ce': 1.109281}
# Three env steps acted as the mode head decides, then three more with its bias forcing physical interaction
# (the intent set-point, compliance and the newest chunk).
EXPECTED_ACTIONS = [
    [1.71315, 0.40401, -1.15014, 3.75405, -0.10205, 4.92098, -0.016],
    [1.08528, 0.12665, 0.22327, -0.51954, -0.00259, -0.46461, -0.04356],
    [0.5674, 0.54064, 0.03629, 1.81672, -0.07157, -5.77634, -0.05003],
    [1.71315, 0.40401, -1.15014, 3.75405, -0.10205, 4.92098, -0.016],
    [0.95732, 0.11382, 1.91116, 3.07459, -0.10077, 1.31364, 0.0036],
    [-1.06947, 0.66291, -0.44948, 7.93195, -0.09815, 2.8378, 0.01564],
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
