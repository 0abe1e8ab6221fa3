"""Force/torque window encoder: causal temporal convolution + per-axis spectrograms.

Both branches read the (B, T_obs, 6) wrench window. The causal convolution keeps
only the newest output, which has seen the whole window and nothing after it. The
spectrogram branch (Hou et al., adaptive compliance) stacks the six per-axis
log-magnitude STFTs as channels of an image for a ResNet-18.
"""

import torch
from torch import Tensor, nn
from torchvision.models import resnet18


class CausalConv1d(nn.Conv1d):
    """Conv1d padded on the left only, so output t depends on inputs <= t."""

    def __init__(self, in_channels: int, out_channels: int, kernel_size: int, dilation: int):
        super().__init__(in_channels, out_channels, kernel_size, dilation=dilation)
        self.left_pad = (kernel_size - 1) * dilation

    def forward(self, x: Tensor) -> Tensor:
        return super().forward(nn.functional.pad(x, (self.left_pad, 0)))


class CausalConvEncoder(nn.Module):
    """(B, T, C_in) -> (B, C) features of the newest time step."""

    def __init__(self, in_channels: int, channels: int, num_layers: int, kernel_size: int = 3):
        super().__init__()
        layers = []
        for i in range(num_layers):
            layers += [CausalConv1d(in_channels if i == 0 else channels, channels, kernel_size, 2**i), nn.GELU()]
        self.net = nn.Sequential(*layers)

    def forward(self, window: Tensor) -> Tensor:
        return self.net(window.transpose(1, 2))[..., -1]


class SpectrogramEncoder(nn.Module):
    """(B, T, 6) -> per-axis log |STFT| (B, 6, F, frames) -> ResNet-18 stem + `stages` stages -> (B, C).

    A 50-sample window gives a 9 x 13 spectrogram: after the stem and two stages the map
    is 2 x 2, so layers 3-4 (10 of ResNet-18's 11 M weights) would convolve 1 x 1 maps.
    """

    def __init__(self, in_channels: int, out_dim: int, n_fft: int, hop: int, stages: int, norm_groups: int = 16):
        super().__init__()
        if stages not in range(1, 5):
            raise ValueError(f"spectrogram_resnet_stages must be 1..4 (ResNet-18 has 4 stages), got {stages}.")
        self.n_fft, self.hop = n_fft, hop
        self.register_buffer("window", torch.hann_window(n_fft), persistent=False)
        net = resnet18(weights=None, norm_layer=lambda c: nn.GroupNorm(norm_groups, c))
        conv1 = nn.Conv2d(in_channels, 64, kernel_size=7, stride=2, padding=3, bias=False)
        layers = [net.layer1, net.layer2, net.layer3, net.layer4][:stages]
        self.resnet = nn.Sequential(conv1, net.bn1, net.relu, net.maxpool, *layers,
                                    nn.AdaptiveAvgPool2d(1), nn.Flatten(), nn.Linear(64 * 2 ** (stages - 1), out_dim))

    def spectrogram(self, window: Tensor) -> Tensor:
        b, t, c = window.shape
        signals = window.transpose(1, 2).reshape(b * c, t)
        stft = torch.stft(signals, self.n_fft, self.hop, window=self.window, return_complex=True, center=True)
        return torch.log1p(stft.abs()).reshape(b, c, *stft.shape[-2:])

    def forward(self, window: Tensor) -> Tensor:
        return self.resnet(self.spectrogram(window))


class ForceEncoder(nn.Module):
    """(B, T_obs, 6) wrench window -> (B, D) force token, from one or both branches."""

    def __init__(self, out_dim: int, use_causal_conv: bool, use_spectrogram: bool, conv_channels: int,
                 conv_layers: int, n_fft: int, hop: int, spectrogram_stages: int = 2, norm_groups: int = 16,
                 in_channels: int = 6):
        super().__init__()
        self.causal = CausalConvEncoder(in_channels, conv_channels, conv_layers) if use_causal_conv else None
        self.spectral = (SpectrogramEncoder(in_channels, out_dim, n_fft, hop, spectrogram_stages, norm_groups)
                         if use_spectrogram else None)
        fused = (conv_channels if use_causal_conv else 0) + (out_dim if use_spectrogram else 0)
        self.project = nn.Sequential(nn.Linear(fused, out_dim), nn.GELU(), nn.Linear(out_dim, out_dim))

    def forward(self, window: Tensor) -> Tensor:
        parts = [branch(window) for branch in (self.causal, self.spectral) if branch is not None]
        return self.project(torch.cat(parts, dim=-1))
