"""The IDAGC network: modality encoders -> mode head -> gated HIE -> causal trunk -> action head.

One forward pass, as in the paper's Fig. 2:

    task embedding -> text MLP ------------------------------> task token (also FiLM condition)
    each view      -> FiLM ResNet-18 (conditioned on task) --> view tokens
    state          -> MLP ------------------------------------> state token
    force window   -> causal conv (+ spectrogram ResNet) -----> force token
    newest hand-track sample [x - x_EE, xdot] -> linear ---------> track token
    [task, views, state, force, track] -> mode head -> mode logits
    [views] -> goal head -> scene goal relative to the EE (training-only auxiliary, extras.goal_weight > 0)
    mode selects X (hand track, + force in physical interaction) -> HIE -> Z -> Z token
    [task, views, state, force, Z, track, action] -> causal Transformer -> action token -> MLP -> chunk
    chunk + current pose from the state -> set-points (state-anchored actions)

The network is only the model: how its chunk is acted on is acting.py's.
"""

from dataclasses import dataclass

import torch
from torch import Tensor, nn

from . import keys
from .action_anchor import ActionAnchor
from .configuration_idagc import IDAGCConfig
from .encoders.force import ForceEncoder
from .encoders.language import TextEncoder
from .encoders.state import StateEncoder
from .encoders.vision import FiLMResNetEncoder
from .heads import ActionHead, TokenHead
from .intent import HumanIntentEncoder, IntentOutput, gated_intent_input
from .intent_frame import IntentFrame
from .trunk import CausalTransformer
from .units import DatasetUnits

# Metres per unit of the track token's hand-to-EE position (the hand is within about a metre of the EE).
TRACK_POSITION_UNIT = 0.1
GOAL_POSITION_UNIT = 0.1  # metres per unit of the goal head's output


@dataclass
class NetworkOutput:
    actions: Tensor  # (B, chunk, A), normalized
    head_actions: Tensor  # (B, chunk, A), the action head's own units (offsets where anchored)
    mode_logits: Tensor | None  # (B, NUM_MODES)
    gating_mode: Tensor | None  # (B,) the mode that selected the HIE input
    intent: IntentOutput | None
    intent_target: Tensor | None = None  # (B, T_fut, 6) the label in the intent frame, when one was given
    intent_anchor: Tensor | None = None  # (B, 6) the newest track sample the intent frame is relative to
    goal: Tensor | None = None  # (B, 3) the goal head's scene goal relative to the EE, in GOAL_POSITION_UNIT


class IDAGCNetwork(nn.Module):
    def __init__(self, config: IDAGCConfig, dataset_stats: dict | None = None):
        super().__init__()
        self.config = config
        extras = config.extras
        d = config.dim_model
        self.text = TextEncoder(d) if config.use_language else None
        self.vision = FiLMResNetEncoder(d, d, config.vision_norm_groups, config.spatial_softmax_keypoints,
                                        config.image_resize, config.vision_weights_path, config.use_film)
        self.state = StateEncoder(config.input_features[keys.STATE].shape[0], d) if config.use_state else None
        self.force = (ForceEncoder(d, config.force_causal_conv, config.force_spectrogram, config.force_conv_channels,
                                   config.force_conv_layers, config.spectrogram_n_fft, config.spectrogram_hop,
                                   config.spectrogram_resnet_stages, config.vision_norm_groups)
                      if config.use_force else None)
        num_obs_tokens = (int(config.use_language) + len(config.camera_keys) + int(config.use_state)
                          + int(config.use_force))
        self.mode_head = (TokenHead(d, num_obs_tokens + int(extras.use_track_token), config.head_hidden_dim,
                                    keys.NUM_MODES)
                          if config.use_mode_head else None)
        self.units = DatasetUnits(dataset_stats, extras.action_anchor_state_indices, config.intent_track_key)
        if config.use_intent:
            self.intent = HumanIntentEncoder(
                input_dim=12, output_dim=6, obs_window=config.obs_window, future_window=config.future_window,
                dim=config.intent_dim, heads=config.intent_heads, dim_feedforward=config.intent_dim_feedforward,
                past_layers=config.intent_past_layers, future_layers=config.intent_future_layers,
                decoder_layers=config.intent_decoder_layers, latent_dim=config.latent_dim, dropout=config.dropout,
                patch=extras.intent_patch_size,
            )
            self.intent_frame = IntentFrame(self.units, extras.intent_position_scale, config.intent_rate_hz)
            self.z_token = nn.Linear(config.latent_dim, d)
        else:
            self.intent = self.intent_frame = None
        # Z is translation invariant (intent frame): where the hand is, relative to the EE, comes in its own token.
        self.track_token = nn.Linear(6, d) if extras.use_track_token else None
        self.action_token = nn.Parameter(torch.randn(1, 1, d) * 0.02)
        self.trunk = CausalTransformer(d, config.n_heads, config.n_layers, config.dim_feedforward, config.dropout,
                                       max_tokens=num_obs_tokens + int(config.use_intent)
                                       + int(extras.use_track_token) + 1)
        self.action_head = ActionHead(d, config.head_hidden_dim, config.chunk_size, config.action_dim)
        self.action_anchor = (ActionAnchor(self.units, extras.action_anchor_state_indices, extras.action_offset_scales)
                              if extras.action_anchor_state_indices else None)
        # The goal head reads the view tokens only, so its loss can be met by looking, not by the state. Built
        # last, so that the other modules' initial weights do not depend on whether it exists.
        first_view = int(config.use_language)
        self.view_tokens = slice(first_view, first_view + len(config.camera_keys))
        self.goal_head = (TokenHead(d, len(config.camera_keys), config.head_hidden_dim, 3)
                          if extras.goal_weight > 0 else None)

    def encode_observation(self, batch: dict[str, Tensor]) -> Tensor:
        """[task, views..., state, force] tokens: (B, N_obs, D)."""
        cfg = self.config
        tokens = []
        task = None
        if self.text is not None:
            if keys.TASK_EMBEDDING not in batch:
                raise KeyError(
                    f"'{keys.TASK_EMBEDDING}' missing: run the IDAGC preprocessor (it embeds the 'task' string), "
                    "or set use_language=false."
                )
            task = self.text(batch[keys.TASK_EMBEDDING])
            tokens.append(task)
        images = torch.stack([batch[key] for key in cfg.camera_keys], dim=1)  # (B, V, 3, H, W)
        b, v = images.shape[:2]
        condition = None if task is None else task.repeat_interleave(v, dim=0)
        tokens.extend(self.vision(images.flatten(0, 1), condition).view(b, v, -1).unbind(1))
        if self.state is not None:
            tokens.append(self.state(batch[keys.STATE]))
        if self.force is not None:
            tokens.append(self.force(batch[keys.FORCE]))
        return torch.stack(tokens, dim=1)

    def intent_input(self, batch: dict[str, Tensor], mode: Tensor) -> tuple[Tensor, Tensor]:
        """(HIE past input X in the intent frame (B, T_obs, 12), newest track sample in metres, m/s (B, 6))."""
        cfg = self.config
        force = None
        if cfg.use_force:
            rotvec = self.action_anchor.pose(batch[keys.STATE])[:, 3:6]
            force = self.intent_frame.base_frame_force(batch[keys.FORCE], rotvec)
        past = gated_intent_input(mode, batch[cfg.intent_track_key], force)
        return self.intent_frame.past(past), self.intent_frame.anchor(past)

    def mode_logits(self, obs_tokens: Tensor, track: Tensor | None) -> Tensor | None:
        """(B, NUM_MODES) from the observation tokens (B, N_obs, D) and the track token (B, 1, D), if any."""
        if self.mode_head is None:
            return None
        return self.mode_head(obs_tokens if track is None else torch.cat([obs_tokens, track], dim=1))

    def track(self, batch: dict[str, Tensor]) -> Tensor | None:
        """The track token (B, 1, D), None without one."""
        return None if self.track_token is None else self.track_token(self.track_token_input(batch)).unsqueeze(1)

    def gating_mode(self, mode_logits: Tensor | None, mode_override: Tensor | None, batch_size: int,
                    device: torch.device) -> Tensor:
        """(B,) the mode that selects the HIE's input: the override (a label), else the mode head's."""
        if mode_override is not None:
            return mode_override
        if mode_logits is not None:
            return mode_logits.argmax(dim=-1)
        return torch.full((batch_size,), self.config.extras.default_mode, dtype=torch.long, device=device)

    def forward(self, batch: dict[str, Tensor], mode_override: Tensor | None = None, future: Tensor | None = None,
                future_mask: Tensor | None = None, sample_z: bool = True, decode_intent: bool = False) -> NetworkOutput:
        """mode_override (B,) gates the HIE instead of the mode head (teacher forcing in training).

        `future` is the label in metres and m/s; `intent.future` of the output is in the intent frame,
        decoded when a label is given or `decode_intent`.
        """
        obs_tokens = self.encode_observation(batch)
        track = self.track(batch)
        mode_logits = self.mode_logits(obs_tokens, track)
        tokens = [obs_tokens]
        intent = mode = target = anchor = None
        if self.intent is not None:
            mode = self.gating_mode(mode_logits, mode_override, obs_tokens.shape[0], obs_tokens.device)
            past, anchor = self.intent_input(batch, mode)
            target = None if future is None else self.intent_frame.encode_future(future, anchor)
            # The decoded trajectory feeds the reconstruction loss and the intent set-point; otherwise skip it.
            intent = self.intent(past, target, future_mask, sample=sample_z, decode=decode_intent or future is not None)
            # The trunk reads the prior's mean, in training as when acting: the posterior sees the future the
            # action chunk is cloned from, so a trunk trained on its Z learns to read the answer off it.
            tokens.append(self.z_token(intent.prior.mean).unsqueeze(1))
            if track is not None:
                tokens.append(track)
            # In autonomous work no human directs the robot: the Z and track tokens are zeroed (without it a
            # policy followed the hand withdrawing after the human let go).
            human = (mode != keys.MODE_AUTONOMOUS).view(-1, 1, 1).to(obs_tokens.dtype)
            tokens[1:] = [token * human for token in tokens[1:]]
        tokens.append(self.action_token.expand(obs_tokens.shape[0], -1, -1))
        features = self.trunk(torch.cat(tokens, dim=1))
        head = self.action_head(features[:, -1])
        actions = head if self.action_anchor is None else self.action_anchor(head, batch[keys.STATE])
        goal = None if self.goal_head is None else self.goal_head(obs_tokens[:, self.view_tokens])
        return NetworkOutput(actions, head, mode_logits, mode, intent, target, anchor, goal)

    def goal_target(self, goal: Tensor, batch: dict[str, Tensor]) -> Tensor:
        """The `intent.goal` label (B, 3), metres in the base frame -> relative to the EE, GOAL_POSITION_UNIT."""
        return (goal - self.action_anchor.pose(batch[keys.STATE])[:, :3]) / GOAL_POSITION_UNIT

    def track_token_input(self, batch: dict[str, Tensor]) -> Tensor:
        """(B, 6): the newest hand sample, its position relative to the EE in units of TRACK_POSITION_UNIT
        (in the action anchor's frame, so reaching the hand is an offset the head already predicts), and its
        normalized velocity. Without x, y, z anchors: the normalized absolute sample."""
        cfg, newest = self.config, batch[self.config.intent_track_key][:, -1]
        if self.action_anchor is None or len(cfg.extras.action_anchor_state_indices) < 3:
            return newest
        hand = self.intent_frame.anchor(batch[cfg.intent_track_key])[:, :3]
        ee = self.action_anchor.pose(batch[keys.STATE])[:, :3]
        return torch.cat([(hand - ee) / TRACK_POSITION_UNIT, newest[:, 3:6]], dim=-1)

    def head_units(self, actions: Tensor, batch: dict[str, Tensor]) -> Tensor:
        """Normalized actions (B, chunk, A) in the action head's units: the behaviour-cloning target."""
        if self.action_anchor is None:
            return actions
        return self.action_anchor.head_units(actions, batch[keys.STATE])
