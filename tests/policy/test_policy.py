"""IDAGCPolicy end to end in-process: learning, save/load, inference modes, missing modalities."""

import logging

import pytest
import torch

from lerobot.policies.factory import make_pre_post_processors

from lerobot_policy_idagc import IDAGCPolicy
from lerobot_policy_idagc.acting import compliance_offset, human_push
from lerobot_policy_idagc.keys import MODE_AUTONOMOUS, MODE_REMOTE
from idagc_bench.baselines.constant_velocity import ConstantVelocityBaseline


def _observation(batch: dict, n: int = 2) -> dict:
    """What an env step gives the preprocessor: observations and the task, no labels, no action."""
    obs = {k: v[:n] for k, v in batch.items() if k.startswith("observation.")}
    obs["task"] = batch["task"][:n]
    return obs


def test_tiny_idagc_overfits_a_tiny_recording(recorded_dataset, build_tiny_policy, load_training_batch):
    """The simulator's recording, all three modes in the batch; free bits off so the loss can fall to ~0."""
    repo_id, root = recorded_dataset
    torch.manual_seed(0)
    policy, pre, _, _ = build_tiny_policy(root, repo_id=repo_id, kl_free_bits=0.0)
    batch = pre(load_training_batch(root, policy.config, repo_id=repo_id)[0])
    assert batch["intent.future"].shape[1:] == (100, 6)  # the label survives LeRobot's processor
    optimizer = torch.optim.AdamW(policy.get_optim_params(), lr=2e-3)
    policy.train()
    history = []
    for _ in range(200):
        loss, info = policy.forward(batch)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        history.append(info)
    first, last = history[0], history[-1]
    assert {"bc", "kl", "recon", "mode_ce", "mode_acc", "loss"} <= set(last)
    assert last["loss"] < first["loss"] / 10, (first, last)
    # The HIE starts at the constant-velocity extrapolation (zero residual), already a fair guess.
    assert last["bc"] < first["bc"] / 10 and last["recon"] < first["recon"] / 5
    assert last["mode_acc"] == 1.0


def test_save_then_load_gives_bit_identical_actions(synthetic_dataset_root, build_tiny_policy,
                                                    load_training_batch, tmp_path):
    torch.manual_seed(0)
    policy, pre, post, _ = build_tiny_policy(synthetic_dataset_root)
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    optimizer = torch.optim.AdamW(policy.get_optim_params(), lr=1e-3)
    for _ in range(3):  # move the weights away from their init
        loss, _ = policy.forward(pre(dict(raw)))
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    for part in (policy, pre, post):
        part.save_pretrained(tmp_path)

    loaded = IDAGCPolicy.from_pretrained(tmp_path)
    loaded_pre, loaded_post = make_pre_post_processors(loaded.config, pretrained_path=str(tmp_path))
    torch.testing.assert_close(loaded.network.units.track_std, policy.network.units.track_std,
                               rtol=0, atol=0)
    policy.reset()
    loaded.reset()
    for _ in range(4):  # several ensembled steps
        obs = _observation(raw)
        want = post(policy.select_action(pre(dict(obs))))
        got = loaded_post(loaded.select_action(loaded_pre(dict(obs))))
        assert torch.equal(want, got)
    assert want.shape == (2, 7)


def test_plain_chunk_execution_queues_n_action_steps(synthetic_dataset_root, build_tiny_policy,
                                                     load_training_batch):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root, temporal_ensemble_coeff=None, n_action_steps=4)
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    obs = pre(_observation(raw))
    chunk = policy.predict_action_chunk(obs)
    assert chunk.shape == (2, 10, 7)
    policy.reset()
    executed = torch.stack([policy.select_action(obs) for _ in range(4)], dim=1)
    torch.testing.assert_close(executed, chunk[:, :4])
    assert len(policy._action_queue) == 0
    policy.reset()
    policy.select_action(obs)
    assert len(policy._action_queue) == 3


def test_physical_newest_chunk_acts_on_the_newest_chunk_only_in_physical_interaction(
        synthetic_dataset_root, build_tiny_policy, load_training_batch):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root, acting={"newest_chunk_in_physical": True})
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    obs = pre(_observation(raw))
    ensembled = []
    for mode in (2, 1):  # the head says physical, then remote
        with torch.no_grad():
            policy.network.mode_head.mlp[-1].bias.copy_(torch.nn.functional.one_hot(torch.tensor(mode), 3) * 1e3)
        policy.reset()
        steps = []
        for k in range(3):  # the observation moves, so the newest chunk and the ensemble differ
            moved = {**obs, "observation.state": obs["observation.state"] + 0.3 * k}
            steps.append((policy.predict_action_chunk(moved)[:, 0], policy.select_action(moved)))
        ensembled.append(steps)
    for newest, acted in ensembled[0]:
        torch.testing.assert_close(acted, newest)
    assert (ensembled[1][-1][1] - ensembled[1][-1][0]).abs().max() > 1e-4, "remote: the ensemble, not the newest"


def test_predict_intent_samples_futures_in_dataset_units(synthetic_dataset_root, build_tiny_policy,
                                                         load_training_batch):
    torch.manual_seed(0)
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root)
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    futures = policy.predict_intent(pre(_observation(raw, 3)), n_samples=5)
    assert futures.shape == (3, 5, 100, 6)
    # Untrained, the HIE's residual is zero: every sample is the hand's constant-velocity extrapolation, in metres.
    expected = ConstantVelocityBaseline().predict(raw["observation.human"][:3].numpy())
    torch.testing.assert_close(futures, torch.from_numpy(expected).unsqueeze(1).expand_as(futures),
                               atol=1e-4, rtol=0)
    torch.nn.init.normal_(policy.network.intent.future_out.weight, std=0.1)  # as if trained: a residual appears
    futures = policy.predict_intent(pre(_observation(raw, 3)), n_samples=5)
    assert (futures[:, 0] - futures[:, 1]).abs().max() > 0, "samples from the prior must differ"
    with pytest.raises(ValueError, match="n_samples"):
        policy.predict_intent(pre(_observation(raw)), n_samples=0)
    # a given mode replaces the mode head's: physical and remote read different windows
    obs = pre(_observation(raw, 3))
    torch.manual_seed(1)
    physical = policy.predict_intent(obs, n_samples=2, mode=torch.full((3,), 2))
    torch.manual_seed(1)
    remote = policy.predict_intent(obs, n_samples=2, mode=torch.full((3,), 1))
    assert (physical - remote).abs().max() > 1e-5


def test_inference_gates_the_intent_input_with_the_predicted_mode(synthetic_dataset_root, build_tiny_policy,
                                                                  load_training_batch):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root)
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    obs = pre(_observation(raw))
    network = policy.network.eval()
    with torch.no_grad():
        for mode in (1, 2):
            network.mode_head.mlp[-1].bias.copy_(torch.nn.functional.one_hot(torch.tensor(mode), 3) * 1e3)
            out = network(obs, sample_z=False)
            forced = network(obs, mode_override=torch.full((2,), mode), sample_z=False)
            assert (out.gating_mode == mode).all()
            torch.testing.assert_close(out.actions, forced.actions, rtol=0, atol=0)
        remote = network(obs, mode_override=torch.full((2,), 1), sample_z=False)
    assert (remote.intent.z - out.intent.z).abs().max() > 1e-5, "physical and remote inputs must differ"


@pytest.mark.parametrize("reads_track", [True, False])
def test_mode_head_reads_where_the_hand_is_through_the_track_token(synthetic_dataset_root, build_tiny_policy,
                                                                   load_training_batch, reads_track):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root, extras={"use_track_token": reads_track})
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    obs = pre(_observation(raw))
    moved = dict(obs, **{"observation.human": obs["observation.human"] + 1.0})  # the hand elsewhere, all else equal
    network = policy.network.eval()
    with torch.no_grad():
        tokens, tokens_moved = network.encode_observation(obs), network.encode_observation(moved)
        torch.testing.assert_close(tokens, tokens_moved, rtol=0, atol=0)  # the encoders do not see the hand
        logits = network.mode_logits(tokens, network.track(obs))
        logits_moved = network.mode_logits(tokens_moved, network.track(moved))
    assert logits.shape == (2, 3)
    assert ((logits - logits_moved).abs().max() > 1e-6) == reads_track


def test_training_gates_with_the_mode_label(synthetic_dataset_root, build_tiny_policy, load_training_batch):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root, dropout=0.0)
    batch = pre(load_training_batch(synthetic_dataset_root, policy.config)[0])
    seen = []
    policy.network.intent.register_forward_pre_hook(lambda _m, args: seen.append(args[0].clone()))
    with torch.no_grad():
        policy.network.mode_head.mlp[-1].bias.copy_(torch.tensor([0.0, 0.0, 1e3]))  # the head says physical
    policy.forward(batch)
    physical = batch["intent.mode"] == 2
    assert physical.any() and (~physical).any()
    assert not seen[0][~physical][..., 6:].any(), "remote samples must get no force, whatever the head says"
    assert seen[0][physical][..., 6:].abs().sum() > 0


def test_goal_head_learns_from_the_views_only_where_a_goal_is_labelled(synthetic_dataset_root, build_tiny_policy,
                                                                       load_training_batch):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root, dropout=0.0)  # the goal head is on by default
    batch = pre(load_training_batch(synthetic_dataset_root, policy.config)[0])
    n = len(batch["observation.state"])
    labelled = torch.arange(n) % 2 == 0
    batch["intent.goal"] = torch.randn(n, 3) * 0.1 + torch.tensor([0.5, 0.0, 0.15])
    batch["intent.goal_mask"] = labelled.float().unsqueeze(-1)
    policy.train()
    loss, info = policy.forward(batch, reduction="none")
    assert info["goal_mm"] > 0
    moved = dict(batch, **{"intent.goal": batch["intent.goal"] + 0.2})
    torch.manual_seed(0)
    loss, _ = policy.forward(batch, reduction="none")
    torch.manual_seed(0)
    loss_moved, _ = policy.forward(moved, reduction="none")
    assert (loss_moved[labelled] != loss[labelled]).all()
    torch.testing.assert_close(loss_moved[~labelled], loss[~labelled])  # an unlabelled frame ignores the label

    network = policy.network
    network.zero_grad()
    out = network(batch)
    policy._goal_loss(out.goal, batch, {}).sum().backward()
    grads = {name: None if p.grad is None else p.grad.abs().sum().item() for name, p in network.named_parameters()}
    assert any(grads[k] for k in grads if k.startswith("vision."))
    assert not any(grads[k] for k in grads if k.startswith(("state.", "force.")))  # the views alone

    plain, _, _, _ = build_tiny_policy(synthetic_dataset_root, extras={"goal_weight": 0.0})
    assert plain.network.goal_head is None and "goal_mm" not in plain.forward(batch)[1]


def test_missing_required_feature_is_an_error_naming_it(reduced_dataset_root, build_tiny_policy):
    with pytest.raises(ValueError, match="observation.force"):
        build_tiny_policy(reduced_dataset_root)
    with pytest.raises(ValueError, match="observation.human"):
        build_tiny_policy(reduced_dataset_root, use_force=False, acting={"compliance_stiffness": None})


def test_action_anchor_outside_the_state_is_an_error_naming_the_fix(synthetic_dataset_root, build_tiny_policy):
    with pytest.raises(ValueError, match=r"outside the 13-D state.*action_anchor_state_indices=\[\]"):
        build_tiny_policy(synthetic_dataset_root, extras={"action_anchor_state_indices": [7, 8, 9, 10, 11, 13]})
    with pytest.raises(ValueError, match="use_state"):
        build_tiny_policy(synthetic_dataset_root, use_state=False)
    with pytest.raises(ValueError, match=r"\[0, 1.0\) s.*pass null"):
        build_tiny_policy(synthetic_dataset_root, acting={"intent_setpoint_lookahead_s": 1.5})
    with pytest.raises(ValueError, match="positive.*--policy.acting.compliance_stiffness=null"):
        build_tiny_policy(synthetic_dataset_root, acting={"compliance_stiffness": 0.0})
    # The acting rules need the pose anchors: without them, an error that names the switch to turn off.
    no_anchors = {"action_anchor_state_indices": [], "action_offset_scales": []}
    with pytest.raises(ValueError, match="--policy.acting.intent_setpoint_lookahead_s=null"):
        build_tiny_policy(synthetic_dataset_root, use_force=False, extras=no_anchors)
    with pytest.raises(ValueError, match="force in the base frame.*--policy.use_force=false"):
        build_tiny_policy(synthetic_dataset_root, extras=no_anchors)
    no_pose_rules = {"intent_setpoint_lookahead_s": None, "compliance_stiffness": None}
    with pytest.raises(ValueError, match="goal_weight.*x, y, z action anchors.*--policy.extras.goal_weight=0"):
        build_tiny_policy(synthetic_dataset_root, use_state=False, use_force=False, extras=no_anchors,
                          acting=no_pose_rules)
    policy, *_ = build_tiny_policy(synthetic_dataset_root, use_state=False, use_force=False,
                                   extras={**no_anchors, "goal_weight": 0.0}, acting=no_pose_rules)
    assert policy.network.action_anchor is None


def test_physical_interaction_set_points_follow_the_predicted_hand(synthetic_dataset_root, build_tiny_policy,
                                                                   load_training_batch):
    policy, pre, post, _ = build_tiny_policy(synthetic_dataset_root, acting={"intent_setpoint_lookahead_s": 0.15,
                                                                             "compliance_stiffness": None})
    policy.eval()
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    obs = _observation(raw, 3)
    with torch.no_grad():
        policy.network.mode_head.mlp[-1].bias.copy_(torch.tensor([0.0, 0.0, 1e3]))  # the head says physical
        head = policy.network(pre(dict(obs)), sample_z=False).actions  # the action head's own chunk
    chunk = post(policy.predict_action_chunk(pre(dict(obs))))  # (3, 10, 7) in dataset units
    # Untrained, the HIE predicts constant velocity: set-point k = EE now + hand velocity * (k / 10 s + 0.15 s),
    # the last one held at the HIE's 1 s horizon.
    hand, ee = obs["observation.human"][:, -1], obs["observation.state"][:, 7:10]
    times = (torch.arange(10) / 10.0 + 0.15).clamp(max=1.0)
    expected = ee[:, None] + hand[:, None, 3:6] * times[None, :, None]
    torch.testing.assert_close(chunk[..., :3], expected, atol=1e-4, rtol=0)
    with torch.no_grad():
        policy.network.mode_head.mlp[-1].bias.copy_(torch.tensor([0.0, 1e3, 0.0]))  # remote: the head's own
    remote = post(policy.predict_action_chunk(pre(dict(obs))))
    assert (remote[..., :3] - expected).abs().max() > 1e-3
    torch.testing.assert_close(chunk[..., 3:], post(head)[..., 3:])  # orientation and gripper: the head's


@pytest.mark.parametrize("switches", [
    # one camera, no force, no hand track, no labels
    dict(use_force=False, use_human_track=False, acting={"compliance_stiffness": None}),
    # LIBERO-like: vision, language, state
    dict(use_force=False, use_intent=False, use_mode_head=False, extras={"use_track_token": False},
         acting={"compliance_stiffness": None, "intent_setpoint_lookahead_s": None}),
])
def test_missing_modalities_train_and_act_by_configuration(reduced_dataset_root, build_tiny_policy,
                                                           load_training_batch, switches, caplog):
    policy, pre, post, _ = build_tiny_policy(reduced_dataset_root, **switches)
    raw, _ = load_training_batch(reduced_dataset_root, policy.config)
    assert policy.config.camera_keys == ["observation.images.front"]
    with caplog.at_level(logging.WARNING):
        for _ in range(2):
            loss, info = policy.forward(pre(dict(raw)))
            loss.backward()
    assert set(info) == {"bc", "loss"}
    if policy.config.use_intent:
        assert sum("intent (KL, recon) loss is off" in r.message for r in caplog.records) == 1
    action = post(policy.select_action(pre(_observation(raw))))
    assert action.shape == (2, 7) and torch.isfinite(action).all()


def test_per_sample_loss_for_lerobot_sample_weighting(synthetic_dataset_root, build_tiny_policy,
                                                      load_training_batch):
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root)
    batch = pre(load_training_batch(synthetic_dataset_root, policy.config)[0])
    batch["action_is_pad"][0, 5:] = True  # padded chunk steps must not count
    policy.eval()  # no dropout; Z is still sampled (from the prior in eval), so fix the seed per call
    torch.manual_seed(0)
    per_sample, info = policy.forward(batch, reduction="none")
    torch.manual_seed(0)
    mean, _ = policy.forward(batch)
    assert per_sample.shape == (8,)
    torch.testing.assert_close(per_sample.mean(), mean)
    batch["action"][0, 5:] += 100.0
    torch.manual_seed(0)
    torch.testing.assert_close(policy.forward(batch, reduction="none")[0], per_sample)


def test_compliance_moves_physical_set_points_by_the_push(synthetic_dataset_root, build_tiny_policy,
                                                          load_training_batch):
    policy, pre, post, _ = build_tiny_policy(synthetic_dataset_root, acting={"compliance_stiffness": 100.0,
                                                                             "intent_setpoint_lookahead_s": None})
    policy.eval()
    raw, _ = load_training_batch(synthetic_dataset_root, policy.config)
    batch = pre(_observation(raw, 3))
    with torch.no_grad():
        policy.network.mode_head.mlp[-1].bias.copy_(torch.tensor([0.0, 0.0, 1e3]))  # the head says physical
        head = post(policy.network(batch, sample_z=False).actions)
        push = human_push(policy.network.units, batch["observation.force"],
                          policy.network.action_anchor.pose(batch["observation.state"])[:, 3:6])
        offset = compliance_offset(push, 100.0)
    assert offset.abs().max() > 1e-3, "the synthetic spring force must push"
    chunk = post(policy.predict_action_chunk(batch))
    torch.testing.assert_close(chunk[..., :3], head[..., :3] + offset.unsqueeze(1), atol=1e-5, rtol=0)
    torch.testing.assert_close(chunk[..., 3:], head[..., 3:])
    with pytest.raises(ValueError, match="use_force=true.*--policy.acting.compliance_stiffness=null"):
        build_tiny_policy(synthetic_dataset_root, use_force=False)


def test_compliance_switched_on_at_acting_time_reads_the_force_in_newtons(synthetic_dataset_root, build_tiny_policy,
                                                                          tmp_path):
    """A checkpoint trained without the switch carries the force statistics the switch needs."""
    import dataclasses

    policy, *_, meta = build_tiny_policy(synthetic_dataset_root, acting={"compliance_stiffness": None})
    policy.save_pretrained(tmp_path)
    config = dataclasses.replace(policy.config, acting=dataclasses.replace(policy.config.acting,
                                                                           compliance_stiffness=300.0))
    loaded = IDAGCPolicy.from_pretrained(tmp_path, config=config)
    std = torch.as_tensor(meta.stats["observation.force"]["std"], dtype=torch.float32).reshape(-1, 6)[-1]
    torch.testing.assert_close(loaded.network.units.force_std, std)
    assert not torch.allclose(loaded.network.units.force_std, torch.ones(6))


def test_intent_patch_that_does_not_divide_the_windows_is_an_error_naming_the_fix():
    from lerobot_policy_idagc import ExtrasConfig, IDAGCConfig

    with pytest.raises(ValueError, match=r"intent_patch_size \(7\) must divide.*--policy.extras.intent_patch_size=10"):
        IDAGCConfig(extras=ExtrasConfig(intent_patch_size=7))


@pytest.mark.parametrize("track_token", [True, False])
def test_the_action_sees_where_the_hand_is_only_through_the_track_token(synthetic_dataset_root, build_tiny_policy,
                                                                        load_training_batch, track_token):
    """The HIE works in a frame relative to the hand's newest sample, so moving the whole hand track
    leaves Z unchanged; the track token is what tells the action decoder where the hand is."""
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root, extras={"use_track_token": track_token})
    obs = pre(_observation(load_training_batch(synthetic_dataset_root, policy.config)[0]))
    moved = dict(obs)
    moved["observation.human"] = obs["observation.human"].clone()
    moved["observation.human"][..., :3] += 0.5  # the same motion half a standard deviation away
    network, remote = policy.network.eval(), torch.full((obs["observation.state"].shape[0],), MODE_REMOTE)
    with torch.no_grad():
        out, out_moved = (network(o, mode_override=remote, sample_z=False) for o in (obs, moved))
    torch.testing.assert_close(out.intent.z, out_moved.intent.z, rtol=0, atol=1e-4)
    changed = (out.actions - out_moved.actions).abs().max().item()
    assert (changed > 1e-4) == track_token, changed


def test_in_autonomous_work_the_action_ignores_the_hand(synthetic_dataset_root, build_tiny_policy,
                                                        load_training_batch):
    """A different hand track (position and motion) changes the action in remote cooperation, not in
    autonomous work."""
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root)
    obs = pre(_observation(load_training_batch(synthetic_dataset_root, policy.config)[0]))
    other = dict(obs, **{"observation.human": obs["observation.human"].flip(0)})  # another sample's hand
    network, b = policy.network.eval(), obs["observation.state"].shape[0]
    changed = {}
    with torch.no_grad():
        for name, mode in (("remote", MODE_REMOTE), ("autonomous", MODE_AUTONOMOUS)):
            modes = torch.full((b,), mode)
            a, a_other = (network(o, mode_override=modes, sample_z=False).actions for o in (obs, other))
            changed[name] = (a - a_other).abs().max().item()
    assert changed["remote"] > 1e-4
    assert changed["autonomous"] < 1e-6, changed


def test_the_track_token_reads_the_hand_relative_to_the_end_effector(synthetic_dataset_root, build_tiny_policy,
                                                                    load_training_batch):
    """Hand and EE moved by the same metres: the same token input (reaching the hand is an offset)."""
    policy, pre, _, _ = build_tiny_policy(synthetic_dataset_root)
    obs = pre(_observation(load_training_batch(synthetic_dataset_root, policy.config)[0]))
    network, shift = policy.network, torch.tensor([0.05, -0.03, 0.02])
    moved = dict(obs)
    moved["observation.state"] = obs["observation.state"].clone()
    moved["observation.state"][:, 7:10] += shift / network.units.state_std[:3]
    moved["observation.human"] = obs["observation.human"].clone()
    moved["observation.human"][..., :3] += shift / network.units.track_std[:3]
    torch.testing.assert_close(network.track_token_input(moved), network.track_token_input(obs), rtol=0, atol=1e-4)
    hand_only = dict(moved, **{"observation.state": obs["observation.state"]})
    assert (network.track_token_input(hand_only) - network.track_token_input(obs))[:, :3].abs().min() > 0.1
