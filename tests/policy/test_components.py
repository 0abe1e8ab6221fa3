"""The network's parts on their own: FiLM, causality, the CVAE, the ensembler, mode gating."""

import math

import numpy as np
import pytest
import torch

from lerobot_policy_idagc.keys import MODE_AUTONOMOUS, MODE_PHYSICAL, MODE_REMOTE
from lerobot_policy_idagc.encoders.force import CausalConvEncoder, ForceEncoder
from lerobot_policy_idagc.encoders.vision import FiLMResNetEncoder
from lerobot_policy_idagc.ensembling import TemporalEnsembler
from lerobot_policy_idagc.intent import DiagonalGaussian, HumanIntentEncoder, gated_intent_input
from lerobot_policy_idagc.trunk import CausalTransformer
from lerobot_policy_idagc.units import DatasetUnits


@pytest.fixture(autouse=True)
def _seed():
    torch.manual_seed(0)


def test_film_starts_as_identity_and_learns_to_use_the_text():
    encoder = FiLMResNetEncoder(out_dim=16, cond_dim=8, num_keypoints=4, image_resize=32).eval()
    images = torch.rand(2, 3, 64, 64)
    text_a, text_b = torch.randn(1, 8).expand(2, 8), torch.randn(1, 8).expand(2, 8)
    with torch.no_grad():
        assert torch.equal(encoder(images, text_a), encoder(images, text_b))  # zero-initialised: no modulation
    # One gradient step on a loss that needs the text to matter makes the features depend on it.
    target = torch.cat([torch.zeros(2, 16), torch.ones(2, 16)])
    loss = (encoder(torch.cat([images, images]), torch.cat([text_a, text_b])) - target).square().mean()
    loss.backward()
    with torch.no_grad():
        for film in encoder.films:
            assert film.weight.grad.abs().max() > 0
            film.weight -= 0.1 * film.weight.grad
        a, a_again, b = encoder(images, text_a), encoder(images, text_a), encoder(images, text_b)
    assert a.shape == (2, 16)
    assert torch.equal(a, a_again)
    assert (a - b).abs().max() > 1e-4
    # The no-FiLM ablation has no conditioning layers and ignores the text.
    plain = FiLMResNetEncoder(out_dim=16, cond_dim=8, num_keypoints=4, image_resize=32, film=False).eval()
    assert plain.films is None
    with torch.no_grad():
        assert torch.equal(plain(images, text_a), plain(images, text_b))


def test_trunk_mask_keeps_earlier_outputs_blind_to_later_tokens():
    trunk = CausalTransformer(dim=16, heads=2, layers=2, dim_feedforward=32, dropout=0.0, max_tokens=8).eval()
    tokens = torch.randn(3, 8, 16)
    perturbed = tokens.clone()
    perturbed[:, 5] += torch.randn(3, 16)  # not a constant shift: LayerNorm would erase that
    with torch.no_grad():
        out, out_perturbed = trunk(tokens), trunk(perturbed)
    torch.testing.assert_close(out[:, :5], out_perturbed[:, :5], rtol=0, atol=1e-6)
    assert (out[:, 5:] - out_perturbed[:, 5:]).abs().amax(dim=(0, 2)).min() > 1e-4


def test_causal_force_convolution_ignores_nothing_before_and_nothing_after():
    encoder = CausalConvEncoder(6, 8, num_layers=3).eval()
    window = torch.randn(2, 50, 6)
    later = window.clone()
    later[:, 30:] += 1.0
    with torch.no_grad():
        early_a = encoder.net(window.transpose(1, 2))[..., :30]
        early_b = encoder.net(later.transpose(1, 2))[..., :30]
        newest_a, newest_b = encoder(window), encoder(later)
    torch.testing.assert_close(early_a, early_b, rtol=0, atol=0)
    assert (newest_a - newest_b).abs().max() > 1e-4


def test_force_encoder_spectrogram_branch_reads_the_window():
    encoder = ForceEncoder(out_dim=16, use_causal_conv=True, use_spectrogram=True, conv_channels=8, conv_layers=2,
                           n_fft=16, hop=4).eval()
    window = torch.randn(2, 50, 6)
    spectrogram = encoder.spectral.spectrogram(window)
    assert spectrogram.shape == (2, 6, 9, 13)  # 6 axes, n_fft/2 + 1 bins, 1 + 50/4 frames
    with torch.no_grad():
        assert encoder(window).shape == (2, 16)
        only_spectral = encoder.spectral(window)
        only_spectral_scaled = encoder.spectral(window * 3)
    assert (only_spectral - only_spectral_scaled).abs().max() > 1e-4


def test_kl_is_non_negative_and_zero_only_for_identical_gaussians():
    q = DiagonalGaussian(torch.randn(64, 8), torch.randn(64, 8))
    p = DiagonalGaussian(torch.randn(64, 8), torch.randn(64, 8))
    kl = q.kl_to(p)
    assert kl.shape == (64,)
    assert (kl >= 0).all() and (kl > 1e-3).all()
    torch.testing.assert_close(q.kl_to(q), torch.zeros(64), rtol=0, atol=1e-5)
    # closed form against torch.distributions
    ref = torch.distributions.kl_divergence(
        torch.distributions.Normal(q.mean, (0.5 * q.log_var).exp()),
        torch.distributions.Normal(p.mean, (0.5 * p.log_var).exp()),
    ).sum(-1)
    torch.testing.assert_close(kl, ref, rtol=1e-4, atol=1e-4)


def _tiny_hie() -> HumanIntentEncoder:
    return HumanIntentEncoder(input_dim=12, output_dim=6, obs_window=50, future_window=100, dim=16, heads=2,
                              dim_feedforward=32, past_layers=1, future_layers=1, decoder_layers=1, latent_dim=4,
                              dropout=0.0)


def test_hie_uses_the_posterior_in_training_and_the_prior_at_inference():
    hie = _tiny_hie()
    past, future = torch.randn(3, 50, 12), torch.randn(3, 100, 6)
    mask = torch.ones(3, 100)
    other_future = future + 2.0

    hie.train()
    out = hie(past, future, mask)
    assert out.prior.mean.shape == out.posterior.mean.shape == (3, 4)
    assert out.future.shape == (3, 100, 6)
    torch.manual_seed(1)
    z_a = hie(past, future, mask).z
    torch.manual_seed(1)
    z_b = hie(past, other_future, mask).z
    assert (z_a - z_b).abs().max() > 1e-4, "training Z must depend on the future (posterior)"

    hie.eval()
    with torch.no_grad():
        eval_a = hie(past, future, mask, sample=False)
        eval_b = hie(past, other_future, mask, sample=False)
    torch.testing.assert_close(eval_a.z, eval_a.prior.mean)
    torch.testing.assert_close(eval_a.z, eval_b.z)
    torch.testing.assert_close(eval_a.future, eval_b.future)


def test_hie_posterior_ignores_padded_future_steps():
    hie = _tiny_hie().eval()
    past, future = torch.randn(2, 50, 12), torch.randn(2, 100, 6)
    mask = torch.ones(2, 100)
    mask[:, 60:] = 0
    changed = future.clone()
    changed[:, 60:] += 5.0
    features, _ = hie.encode_past(past)
    with torch.no_grad():
        a = hie.encode_future(future, mask, features)
        b = hie.encode_future(changed, mask, features)
    torch.testing.assert_close(a.mean, b.mean, rtol=0, atol=1e-5)


def _offline_ensemble(chunks: list[torch.Tensor], coeff: float) -> list[torch.Tensor]:
    """Reference: for each step, the weighted average of every chunk's prediction for it, oldest weighted exp(0)."""
    k = chunks[0].shape[1]
    actions = []
    for t in range(len(chunks)):
        sources = list(range(max(0, t - k + 1), t + 1))
        weights = [math.exp(-coeff * i) for i in range(len(sources))]
        total = sum(w * chunks[s][:, t - s] for w, s in zip(weights, sources, strict=True))
        actions.append(total / sum(weights))
    return actions


@pytest.mark.parametrize("coeff", [0.01, 0.5, -0.2])
def test_ensembler_online_equals_offline_weighted_average(coeff):
    chunks = [torch.randn(2, 5, 3, dtype=torch.float64) for _ in range(12)]
    ensembler = TemporalEnsembler(coeff, chunk_size=5)
    online = [ensembler.update(c) for c in chunks]
    for got, want in zip(online, _offline_ensemble(chunks, coeff), strict=True):
        torch.testing.assert_close(got, want, rtol=1e-12, atol=1e-12)
    ensembler.reset()
    torch.testing.assert_close(ensembler.update(chunks[3]), chunks[3][:, 0])


def test_mode_gating_adds_force_in_physical_interaction_only():
    track, force = torch.randn(3, 50, 6), torch.randn(3, 50, 6)
    mode = torch.tensor([MODE_PHYSICAL, MODE_REMOTE, MODE_AUTONOMOUS])
    x = gated_intent_input(mode, track, force)
    assert x.shape == (3, 50, 12)
    torch.testing.assert_close(x[0], torch.cat([track[0], force[0]], -1))
    torch.testing.assert_close(x[1], torch.cat([track[1], torch.zeros(50, 6)], -1))
    torch.testing.assert_close(x[2], torch.cat([track[2], torch.zeros(50, 6)], -1))
    assert not gated_intent_input(mode, track, None)[:, :, 6:].any()  # without force the slot stays zero


INTENT_STATS = {
    "observation.human": {"mean": [0.4, 0.1, 0.3, 0, 0, 0], "std": [0.1, 0.2, 0.05, 0.3, 0.3, 0.3]},
    "intent.future": {"mean": [0.4, 0.1, 0.3, 0.01, 0, 0], "std": [0.1, 0.2, 0.05, 0.2, 0.2, 0.1]},
}


def intent_frame(position_scale: float = 0.05):
    from lerobot_policy_idagc.intent_frame import IntentFrame

    return IntentFrame(DatasetUnits(INTENT_STATS, [], "observation.human"), position_scale)


def test_intent_frame_round_trip_and_translation_invariance():
    frame = intent_frame()
    past = torch.randn(2, 50, 12)
    anchor = frame.anchor(past)
    future = torch.randn(2, 100, 6)
    torch.testing.assert_close(frame.decode_future(frame.encode_future(future, anchor), anchor), future)
    # Moving the whole past by 0.3 m along x changes neither the HIE input nor the encoded relative future.
    shifted = past.clone()
    shifted[..., 0] += 0.3 / 0.1
    moved = future.clone()
    moved[..., 0] += 0.3
    torch.testing.assert_close(frame.past(shifted), frame.past(past))
    torch.testing.assert_close(frame.encode_future(moved, frame.anchor(shifted)), frame.encode_future(future, anchor))
    with pytest.raises(ValueError, match="position_scale"):
        intent_frame(position_scale=0.0)


def test_intent_frame_zero_output_is_the_constant_velocity_extrapolation():
    from idagc_bench.baselines.constant_velocity import ConstantVelocityBaseline

    frame = intent_frame()
    past = torch.randn(3, 50, 12)
    metres = past[..., :6] * frame.units.track_std + frame.units.track_mean  # the track in dataset units
    expected = ConstantVelocityBaseline().predict(metres.numpy())
    decoded = frame.decode_future(torch.zeros(3, 100, 6), frame.anchor(past))
    torch.testing.assert_close(decoded, torch.from_numpy(expected), atol=1e-5, rtol=0)
    # A hand that really moves at constant velocity is a zero residual: nothing left to learn.
    torch.testing.assert_close(frame.encode_future(torch.from_numpy(expected), frame.anchor(past)),
                               torch.zeros(3, 100, 6), atol=1e-4, rtol=0)


def test_intent_frame_position_units_grow_with_the_horizon():
    frame = intent_frame()
    past = torch.randn(2, 50, 12)
    anchor = frame.anchor(past)
    ones = torch.zeros(2, 100, 6)
    ones[..., :3] = 1.0
    moved = frame.decode_future(ones, anchor) - frame.decode_future(torch.zeros(2, 100, 6), anchor)
    # One model unit is 0.5 mm at the first 10 ms step and 5 cm at the 1 s horizon.
    expected = (torch.arange(1, 101) / 100 * 0.05).view(1, 100, 1).expand(2, 100, 3)
    torch.testing.assert_close(moved[..., :3], expected)
    assert not moved[..., 3:].any()


def test_hie_patches_tokens_and_keeps_the_sample_shapes():
    hie = HumanIntentEncoder(input_dim=12, output_dim=6, obs_window=50, future_window=100, dim=16, heads=2,
                             dim_feedforward=32, past_layers=1, future_layers=1, decoder_layers=1, latent_dim=4,
                             dropout=0.0, patch=10).eval()
    assert hie.past_pos.shape == (5, 16) and hie.future_pos.shape == (10, 16)
    past, future = torch.randn(2, 50, 12), torch.randn(2, 100, 6)
    mask = torch.ones(2, 100)
    mask[0] = 0  # the last frame of an episode: no future sample inside it
    mask[1, 65:] = 0  # padding from mid-patch: the whole patch 60..69 is left out
    out = hie(past, future, mask)
    assert out.future.shape == (2, 100, 6) and torch.isfinite(out.posterior.mean).all()
    changed = future.clone()
    changed[1, 60:] += 5.0
    torch.testing.assert_close(hie(past, changed, mask).posterior.mean, out.posterior.mean)
    changed[1, 55] += 5.0  # a sample of a complete patch reaches the posterior
    assert (hie(past, changed, mask).posterior.mean[1] - out.posterior.mean[1]).abs().max() > 1e-5
    with pytest.raises(ValueError, match="must divide obs_window"):
        HumanIntentEncoder(12, 6, 50, 100, 16, 2, 32, 1, 1, 1, 4, 0.0, patch=7)


def test_action_anchor_zero_offsets_hold_the_current_pose():
    from lerobot_policy_idagc.action_anchor import ActionAnchor

    stats = {"observation.state": {"mean": torch.linspace(-1, 1, 13), "std": torch.linspace(0.1, 2, 13)},
             "action": {"mean": torch.tensor([0.4, 0.0, 0.3, 0.0, 0.0, 0.1, 0.5]),
                        "std": torch.tensor([0.1, 0.2, 0.05, 0.1, 0.1, 0.3, 0.5])}}
    units = [0.03, 0.03, 0.03, 0.1, 0.1, 0.1]
    indices = [7, 8, 9, 10, 11, 12]
    anchor = ActionAnchor(DatasetUnits(stats, indices, "observation.human"), indices, units)
    state = torch.randn(4, 13)

    def dataset_units(actions):
        return actions[..., :6] * stats["action"]["std"][:6] + stats["action"]["mean"][:6]

    pose = state[:, 7:13] * stats["observation.state"]["std"][7:13] + stats["observation.state"]["mean"][7:13]
    actions = anchor(torch.zeros(4, 10, 7), state)
    torch.testing.assert_close(dataset_units(actions), pose.unsqueeze(1).expand(4, 10, 6))  # every step holds
    assert not actions[..., 6].any(), "the gripper command stays absolute"
    # One head unit at chunk step k moves the set-point by (k + 1) * unit, in metres / radians.
    ones = anchor(torch.ones(4, 10, 7), state)
    steps = torch.arange(1, 11).view(1, 10, 1)
    torch.testing.assert_close(dataset_units(ones) - dataset_units(actions), steps * torch.tensor(units).expand(4, 10, 6))
    head = torch.randn(4, 10, 7)
    torch.testing.assert_close(anchor.head_units(anchor(head, state), state), head)  # the BC target's inverse
    stats["action"]["std"][4] = 0.0  # a dimension the data never varies stays absolute
    constant = ActionAnchor(DatasetUnits(stats, indices, "observation.human"), indices, units)
    assert not constant(torch.zeros(4, 10, 7), state)[..., 4].any()
    torch.testing.assert_close(constant.head_units(constant(head, state), state), head)
    with pytest.raises(ValueError, match="action_offset_scales"):
        ActionAnchor(DatasetUnits(stats, [7, 8, 9], "observation.human"), [7, 8, 9], [0.03])


def test_vision_encoder_loads_a_local_torchvision_weights_file(tmp_path):
    from torchvision.models import resnet18

    reference = resnet18(weights=None)  # BatchNorm weights: their running stats have no GroupNorm slot
    path = tmp_path / "resnet18.pt"
    torch.save(reference.state_dict(), path)
    encoder = FiLMResNetEncoder(out_dim=16, cond_dim=8, weights_path=str(path))
    torch.testing.assert_close(encoder.stem[0].weight, reference.conv1.weight, rtol=0, atol=0)
    torch.testing.assert_close(encoder.blocks[-1].conv2.weight, reference.layer2[1].conv2.weight, rtol=0, atol=0)
    with pytest.raises(FileNotFoundError, match="vision_weights_path"):
        FiLMResNetEncoder(out_dim=16, cond_dim=8, weights_path=str(tmp_path / "missing.pt"))


def test_compliance_pushes_the_set_point_along_the_base_frame_force():
    from lerobot_env_ur5hrc.kinematics import tool_matrix

    from lerobot_policy_idagc.acting import compliance_offset, human_push
    from lerobot_policy_idagc.frames import rotvec_to_matrix

    rotvecs = torch.randn(5, 3) * 0.5
    expected = torch.from_numpy(np.stack([tool_matrix(r) for r in rotvecs.double().numpy()])).float()
    torch.testing.assert_close(rotvec_to_matrix(rotvecs) @ torch.diag(torch.tensor([1.0, -1.0, -1.0])), expected,
                               atol=1e-5, rtol=0)
    stats = {"observation.force": {"mean": [1.0, 0, 0, 0, 0, 0], "std": [2.0, 2.0, 2.0, 1, 1, 1]}}
    units = DatasetUnits(stats, [], "observation.human")
    sensor = torch.zeros(2, 50, 6)
    sensor[0, -5:, :3] = torch.tensor([11.0, 0.0, 0.0])  # 11 N along sensor x, in dataset units
    sensor[1, -5:, :3] = torch.tensor([0.3, 0.0, 0.0])  # inside the 0.5 N deadband
    normalized = (sensor - torch.tensor(stats["observation.force"]["mean"])) / torch.tensor(
        stats["observation.force"]["std"])
    yaw = torch.tensor([[0.0, 0.0, math.pi / 2], [0.0, 0.0, 0.0]])  # tool turned 90 deg about the base z
    offset = compliance_offset(human_push(units, normalized, yaw), 200.0)
    push = torch.from_numpy(tool_matrix(yaw[0].double().numpy())).float() @ torch.tensor([11.0, 0, 0])
    torch.testing.assert_close(human_push(units, normalized, yaw)[0], push, atol=1e-5, rtol=0)
    torch.testing.assert_close(offset[0], push / push.norm() * (11.0 - 0.5) / 200.0, atol=1e-6, rtol=0)
    assert not offset[1].any(), "a push inside the deadband moves nothing"
