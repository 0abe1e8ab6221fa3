"""IDAGCPolicy: the LeRobot glue around IDAGCNetwork (losses, chunk queue, ensembling) and Acting."""

import logging
from collections import deque
from pathlib import Path

import torch
import torch.nn.functional as F
from huggingface_hub.errors import HfHubHTTPError
from lerobot.policies.pretrained import PreTrainedPolicy
from lerobot.utils.constants import ACTION
from torch import Tensor

from . import keys
from .acting import Acting
from .configuration_idagc import IDAGCConfig
from .ema import WeightAverage
from .ensembling import TemporalEnsembler
from .input_checks import check_batch
from .model_card import idagc_model_card
from .network import GOAL_POSITION_UNIT, IDAGCNetwork

logger = logging.getLogger(__name__)


class IDAGCPolicy(PreTrainedPolicy):
    """Intent-driven adaptive generalized collaboration policy (IDAGC).

    Loss = alpha * KL(q(Z|X,Y) || p(Z|X)) + beta * recon(Y) + gamma * BC + mode_weight * CE(mode)
    (+ extras.goal_weight * the goal head's squared error, where configured).
    The intent label Y reaches the network in metres and m/s; the network's IntentFrame
    (buffers saved with the policy) maps it to the HIE's anchored units, and
    `predict_intent` maps samples back to metres and m/s.
    """

    config_class = IDAGCConfig
    name = "idagc"

    def __init__(self, config: IDAGCConfig, dataset_stats: dict[str, dict[str, Tensor]] | None = None, **kwargs):
        super().__init__(config)
        config.validate_features()
        self.config = config
        self.network = IDAGCNetwork(config, dataset_stats)
        decay = config.extras.ema_decay
        self.weight_average = WeightAverage(self.network, decay) if decay is not None else None
        self.acting = Acting(config)
        if config.extras.intent_pretrain_steps:  # saved, so --resume knows whether the HIE phase is over
            self.register_buffer("optimizer_steps", torch.zeros((), dtype=torch.long))
        self._warned: set[str] = set()
        self.ensembler = (TemporalEnsembler(config.temporal_ensemble_coeff, config.chunk_size)
                          if config.temporal_ensemble_coeff is not None else None)
        self.reset()

    def generate_model_card(self, dataset_repo_id, model_type, license, tags, cfg=None, dataset_meta=None):
        return idagc_model_card(self.config, dataset_repo_id, license, tags, cfg, dataset_meta)

    def push_model_to_hub(self, cfg, *args, **kwargs):
        """LeRobot's push, with an error that says where the (intact) local checkpoint is and how to retry."""
        try:
            return super().push_model_to_hub(cfg, *args, **kwargs)
        except HfHubHTTPError as err:
            local = Path(cfg.output_dir) / "checkpoints" / "last" / "pretrained_model"
            status = getattr(err.response, "status_code", "?")
            raise RuntimeError(
                f"Pushing the IDAGC policy to '{self.config.repo_id}' failed (HTTP {status}). "
                f"The trained policy is saved locally in {local}; retry the upload with "
                f"`hf upload {self.config.repo_id} {local} --repo-type model`."
            ) from err

    def get_optim_params(self) -> list:
        return [p for p in self.parameters() if p.requires_grad]

    def update(self) -> None:
        """Called by lerobot-train after every optimizer step: the weight average follows the weights, and
        the step count that ends the HIE's pre-training advances."""
        if self.weight_average is not None:
            self.weight_average.update(self.network)
        if self.config.extras.intent_pretrain_steps:
            self.optimizer_steps += 1

    @property
    def acting_network(self) -> IDAGCNetwork:
        """The network that acts and predicts: the weight average once it has been updated, else the weights
        (a checkpoint trained without the average loads none)."""
        average = self.weight_average
        return average.network if average is not None and average.updates > 0 else self.network

    def reset(self) -> None:
        """Call on every env reset: drops queued actions and the ensembler's running averages."""
        if self.ensembler is not None:
            self.ensembler.reset()
        self._action_queue: deque[Tensor] = deque([], maxlen=self.config.n_action_steps)

    def _warn_once(self, key: str, message: str) -> None:
        if key not in self._warned:
            self._warned.add(key)
            logger.warning(message)

    def _labels(self, batch: dict[str, Tensor]) -> tuple[Tensor | None, Tensor | None, Tensor | None]:
        """(future in metres, m/s (B, T, 6), future mask (B, T), mode (B,)), each None when absent."""
        cfg = self.config
        future = mask = mode = None
        if cfg.use_intent:
            if keys.FUTURE in batch:
                future = batch[keys.FUTURE].float()
                mask = batch.get(keys.FUTURE_MASK)
                mask = torch.ones(future.shape[:2], device=future.device) if mask is None else mask.float()
            else:
                self._warn_once("future", f"IDAGC: no '{keys.FUTURE}' label in the batch: "
                                          "the intent (KL, recon) loss is off.")
        if cfg.use_mode_head or cfg.use_intent:
            if keys.MODE in batch:
                mode = batch[keys.MODE].long().reshape(-1)
            elif cfg.use_mode_head:
                self._warn_once("mode", f"IDAGC: no '{keys.MODE}' label in the batch: the mode loss is off.")
        return future, mask, mode

    def forward(self, batch: dict[str, Tensor], reduction: str = "mean") -> tuple[Tensor, dict[str, float]]:
        cfg = self.config
        future, future_mask, mode = self._labels(batch)
        gating = mode if (cfg.extras.teacher_forced_mode_gating and mode is not None) else None
        out = self.network(batch, mode_override=gating, future=future, future_mask=future_mask)

        # Behaviour cloning: squared error over the chunk in the head's units (anchored offsets), padding excluded.
        pad = batch.get(f"{ACTION}_is_pad")
        valid = torch.ones(out.actions.shape[:2], dtype=torch.bool, device=out.actions.device) if pad is None else ~pad
        target = self.network.head_units(batch[ACTION], batch)
        sq = F.mse_loss(out.head_actions, target, reduction="none").mean(-1)  # (B, chunk)
        bc = (sq * valid).sum(1) / valid.sum(1).clamp_min(1)
        info = {"bc": bc.mean().item()}
        pretraining = bool(cfg.extras.intent_pretrain_steps and self.training
                           and self.optimizer_steps < cfg.extras.intent_pretrain_steps)
        per_sample = torch.zeros_like(bc) if pretraining else cfg.gamma * bc

        if out.intent is not None and out.intent.posterior is not None:
            kl = out.intent.posterior.kl_to(out.intent.prior)  # (B,)
            err = F.mse_loss(out.intent.future, out.intent_target, reduction="none").mean(-1)  # (B, T_fut)
            recon = (err * future_mask).sum(1) / future_mask.sum(1).clamp_min(1)
            per_sample = per_sample + cfg.alpha * kl.clamp_min(cfg.kl_free_bits) + cfg.beta * recon
            info.update(kl=kl.mean().item(), recon=recon.mean().item())

        if out.mode_logits is not None and mode is not None:
            ce = F.cross_entropy(out.mode_logits, mode, reduction="none")
            per_sample = per_sample + (0.0 if pretraining else cfg.mode_weight) * ce
            info.update(mode_ce=ce.mean().item(),
                        mode_acc=(out.mode_logits.argmax(-1) == mode).float().mean().item())

        if out.goal is not None:
            per_sample = per_sample + self._goal_loss(out.goal, batch, info)

        loss = per_sample if reduction == "none" else per_sample.mean()
        info["loss"] = per_sample.mean().item()
        return loss, info

    def _goal_loss(self, predicted: Tensor, batch: dict[str, Tensor], info: dict) -> Tensor:
        """goal_weight * squared error of the goal head (B,), zero on frames without a goal."""
        if keys.GOAL not in batch:
            self._warn_once("goal", f"IDAGC: no '{keys.GOAL}' label in the batch: the goal loss is off.")
            return predicted.new_zeros(predicted.shape[0])
        target = self.network.goal_target(batch[keys.GOAL].float(), batch)
        mask = batch[keys.GOAL_MASK].float().reshape(-1) if keys.GOAL_MASK in batch else predicted.new_ones(len(predicted))
        error = (predicted - target).norm(dim=-1)
        info["goal_mm"] = ((error * mask).sum() / mask.sum().clamp_min(1)).item() * GOAL_POSITION_UNIT * 1000
        return self.config.extras.goal_weight * F.mse_loss(predicted, target, reduction="none").mean(-1) * mask

    @torch.inference_mode()
    def predict_action_chunk(self, batch: dict[str, Tensor], **kwargs) -> Tensor:
        """(B, chunk, A), normalized, as acted (acting.py); Z is the prior's mean and the mode head gates the HIE."""
        return self._chunk_and_mode(batch)[0]

    def _chunk_and_mode(self, batch: dict[str, Tensor]) -> tuple[Tensor, Tensor]:
        """The acted chunk (B, chunk, A) and the collaboration mode (B,) it was acted in."""
        self.eval()
        network = self.acting_network
        decode = self.config.acting.intent_setpoint_lookahead_s is not None
        out = network(batch, sample_z=False, decode_intent=decode)
        mode = self.acting.mode(network, out)
        return self.acting.chunk(network, out, batch, mode), mode

    @torch.inference_mode()
    def select_action(self, batch: dict[str, Tensor], **kwargs) -> Tensor:
        """(B, A): the ensembled action (a model call every step), or the next queued one of a plain chunk."""
        self.eval()
        check_batch(batch, self._queued_batch_size())
        if self.ensembler is not None:
            chunk, mode = self._chunk_and_mode(batch)
            return self.acting.action(self.ensembler.update(chunk), chunk, mode)
        if not self._action_queue:
            chunk = self.predict_action_chunk(batch)[:, : self.config.n_action_steps]
            self._action_queue.extend(chunk.transpose(0, 1))
        return self._action_queue.popleft()

    def _queued_batch_size(self) -> int | None:
        """The batch size of the actions held since the last reset (ensemble or queue), None when empty."""
        if self.ensembler is not None:
            held = self.ensembler.weighted_sum
            return None if held is None else held.shape[0]
        return self._action_queue[0].shape[0] if self._action_queue else None

    @torch.no_grad()
    def predict_mode(self, batch: dict[str, Tensor]) -> Tensor:
        """(B,) predicted collaboration mode: 0 autonomous, 1 remote, 2 physical."""
        self.eval()
        network = self.acting_network
        tokens = network.encode_observation(batch)
        logits = network.mode_logits(tokens, network.track(batch))
        return network.gating_mode(logits, None, tokens.shape[0], tokens.device)

    @torch.no_grad()
    def predict_intent(self, batch: dict[str, Tensor], n_samples: int = 1, mode: Tensor | None = None) -> Tensor:
        """K future-trajectory samples from the prior, (B, K, T_fut, 6) [x, y, z, vx, vy, vz] in dataset units.

        The batch is a preprocessed one (normalized windows, task embedding). The HIE input is
        gated by the predicted mode, as at inference, unless `mode` (B,) is given (e.g. the
        `intent.mode` label, to score the intent encoder apart from the mode head).
        """
        network = self.acting_network
        if network.intent is None:
            raise RuntimeError("predict_intent needs the intent encoder (use_intent=true).")
        if n_samples < 1:
            raise ValueError(f"n_samples must be >= 1, got {n_samples}.")
        past, anchor = network.intent_input(batch, self.predict_mode(batch) if mode is None else mode.reshape(-1))
        futures = network.intent.sample_futures(past, n_samples)  # (B, K, T_fut, 6), intent frame
        return network.intent_frame.decode_future(futures, anchor.unsqueeze(1))
