"""Human intent encoder (HIE): a Transformer CVAE over the human's motion (AgentFormer-style).

    p(Y | X) = integral p(Y | X, Z) p(Z | X) dZ

X is the past window (B, T_obs, 12) = [x, xdot, f_h] (f_h zero outside physical
interaction), Y the future (B, T_fut, 6) = [x, xdot]. The past encoder
(self-attention) gives the prior p(Z|X); the future encoder (self-attention, then
future-past cross-attention with Q from the future and K, V from the past) gives
the posterior q(Z|X,Y); the decoder turns Z and the past features into Y.
Z comes from the posterior in training and from the prior at inference.

Each token is a patch of `patch` consecutive samples (0.1 s at 100 Hz with the
default 10): 5 past and 10 future tokens instead of 50 and 100. Over single-sample
tokens the HIE took about 65 % of a CPU-sized training forward pass, and a 0.1 s
patch also shows the acceleration that a single sample does not.
"""

from dataclasses import dataclass

import torch
from torch import Tensor, nn

from .keys import MODE_PHYSICAL


def gated_intent_input(mode: Tensor, track: Tensor, force: Tensor | None) -> Tensor:
    """The paper's eq. 1: the collaboration mode selects X. mode (B,), track and force windows (B, T, 6) ->
    X (B, T, 12) = [x, xdot, f_h] in physical interaction, [x, xdot, 0] otherwise (one input layer for all).

    x is the human track in every mode: while the hand holds the EE handle that track is the handle's
    motion, the signal the `intent.future` label continues. Without a hand track the EE motion is x.
    """
    physical = (mode == MODE_PHYSICAL).view(-1, 1, 1)
    zeros = torch.zeros_like(track)
    wrench = zeros if force is None else torch.where(physical, force, zeros)
    return torch.cat([track, wrench], dim=-1)


@dataclass
class DiagonalGaussian:
    mean: Tensor  # (B, L)
    log_var: Tensor  # (B, L)

    def sample(self) -> Tensor:
        return self.mean + torch.randn_like(self.mean) * (0.5 * self.log_var).exp()

    def kl_to(self, other: "DiagonalGaussian") -> Tensor:
        """KL(self || other) per sample, summed over latent dimensions: (B,)."""
        var_ratio = (self.log_var - other.log_var).exp()
        mean_term = (self.mean - other.mean).pow(2) / other.log_var.exp()
        return 0.5 * (var_ratio + mean_term - 1 - (self.log_var - other.log_var)).sum(-1)


@dataclass
class IntentOutput:
    z: Tensor  # (B, L) the latent the trunk receives
    prior: DiagonalGaussian
    posterior: DiagonalGaussian | None  # None when no future label was given
    future: Tensor | None  # (B, T_fut, 6) decoded future x, xdot (intent-frame units); None if not decoded


def _encoder_layers(dim: int, heads: int, ff: int, dropout: float, n: int) -> nn.TransformerEncoder:
    layer = nn.TransformerEncoderLayer(dim, heads, ff, dropout, activation="gelu", batch_first=True, norm_first=True)
    return nn.TransformerEncoder(layer, n, enable_nested_tensor=False)


def _decoder_layers(dim: int, heads: int, ff: int, dropout: float, n: int) -> nn.TransformerDecoder:
    layer = nn.TransformerDecoderLayer(dim, heads, ff, dropout, activation="gelu", batch_first=True, norm_first=True)
    return nn.TransformerDecoder(layer, n)


def _gaussian_head(dim: int, latent_dim: int) -> nn.Sequential:
    return nn.Sequential(nn.Linear(dim, dim), nn.GELU(), nn.Linear(dim, 2 * latent_dim))


def _to_gaussian(params: Tensor) -> DiagonalGaussian:
    mean, log_var = params.chunk(2, dim=-1)
    return DiagonalGaussian(mean, log_var.clamp(-10.0, 10.0))


class HumanIntentEncoder(nn.Module):
    def __init__(self, input_dim: int, output_dim: int, obs_window: int, future_window: int, dim: int, heads: int,
                 dim_feedforward: int, past_layers: int, future_layers: int, decoder_layers: int, latent_dim: int,
                 dropout: float, patch: int = 1):
        super().__init__()
        if patch < 1 or obs_window % patch or future_window % patch:
            raise ValueError(f"the intent patch ({patch} samples) must divide obs_window ({obs_window}) and "
                             f"future_window ({future_window})")
        self.patch, self.output_dim = patch, output_dim
        self.past_in = nn.Linear(input_dim * patch, dim)
        self.past_pos = nn.Parameter(torch.randn(obs_window // patch, dim) * 0.02)
        self.past_encoder = _encoder_layers(dim, heads, dim_feedforward, dropout, past_layers)
        self.prior_head = _gaussian_head(dim, latent_dim)

        self.future_in = nn.Linear(output_dim * patch, dim)
        self.future_pos = nn.Parameter(torch.randn(future_window // patch, dim) * 0.02)
        self.future_encoder = _decoder_layers(dim, heads, dim_feedforward, dropout, future_layers)
        self.posterior_head = _gaussian_head(dim, latent_dim)

        self.z_in = nn.Linear(latent_dim, dim)
        self.decoder = _decoder_layers(dim, heads, dim_feedforward, dropout, decoder_layers)
        self.future_out = nn.Linear(dim, output_dim * patch)
        # Zero residual at the start: the first prediction is the frame's reference (constant velocity).
        nn.init.zeros_(self.future_out.weight)
        nn.init.zeros_(self.future_out.bias)

    def encode_past(self, past: Tensor) -> tuple[Tensor, DiagonalGaussian]:
        """(B, T_obs, input_dim) -> past features (B, T_obs, dim), prior p(Z|X)."""
        features = self.past_encoder(self.past_in(self._patches(past)) + self.past_pos)
        return features, _to_gaussian(self.prior_head(features.mean(dim=1)))

    def encode_future(self, future: Tensor, future_mask: Tensor, past_features: Tensor) -> DiagonalGaussian:
        """(B, T_fut, output_dim) + past features -> posterior q(Z|X,Y); padded future steps are ignored."""
        # A patch counts only if all its samples lie inside the episode; a future wholly past the end (the
        # last frame: held last values) keeps its first patch, so attention has a key to attend to.
        pad = self._patches(future_mask.unsqueeze(-1)).amin(-1) <= 0
        pad[:, 0] &= ~pad.all(dim=1)
        features = self.future_encoder(
            self.future_in(self._patches(future)) + self.future_pos, past_features, tgt_key_padding_mask=pad
        )
        weights = (~pad).float().unsqueeze(-1)
        pooled = (features * weights).sum(1) / weights.sum(1).clamp_min(1.0)
        return _to_gaussian(self.posterior_head(pooled))

    def decode(self, z: Tensor, past_features: Tensor) -> Tensor:
        """Z (B, L) + past features -> future (B, T_fut, output_dim), all steps at once."""
        queries = self.future_pos.unsqueeze(0) + self.z_in(z).unsqueeze(1)
        out = self.future_out(self.decoder(queries, past_features))  # (B, T_fut / patch, patch * output_dim)
        return out.reshape(out.shape[0], -1, self.output_dim)

    def _patches(self, x: Tensor) -> Tensor:
        """(B, T, C) -> (B, T / patch, patch * C), samples in time order within a patch."""
        return x.reshape(x.shape[0], x.shape[1] // self.patch, -1)

    def forward(self, past: Tensor, future: Tensor | None = None, future_mask: Tensor | None = None,
                sample: bool = True, decode: bool = True) -> IntentOutput:
        """With a future label in training Z ~ q(Z|X,Y); otherwise Z from p(Z|X) (its mean unless sample).

        decode=False skips the trajectory decoder: acting needs only Z.
        """
        past_features, prior = self.encode_past(past)
        posterior = None
        if future is not None:
            if future_mask is None:
                future_mask = torch.ones(future.shape[:2], device=future.device)
            posterior = self.encode_future(future, future_mask, past_features)
        if posterior is not None and self.training:
            z = posterior.sample()
        else:
            z = prior.sample() if sample else prior.mean
        return IntentOutput(z, prior, posterior, self.decode(z, past_features) if decode else None)

    @torch.no_grad()
    def sample_futures(self, past: Tensor, n_samples: int) -> Tensor:
        """K futures from the prior: (B, K, T_fut, output_dim)."""
        past_features, prior = self.encode_past(past)
        samples = [self.decode(prior.sample(), past_features) for _ in range(n_samples)]
        return torch.stack(samples, dim=1)
