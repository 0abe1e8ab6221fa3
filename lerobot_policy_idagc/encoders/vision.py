"""FiLM-conditioned ResNet-18 (stem + layer1 + layer2) shared by all camera views.

BAKU's recipe: GroupNorm instead of BatchNorm (small batches, frozen statistics are
meaningless for a randomly initialised net), FiLM after every residual block so the
task instruction can steer what the image features attend to, spatial softmax
keypoints as the view's summary.
"""

from pathlib import Path

import torch
import torch.nn.functional as F
from torch import Tensor, nn
from torchvision.models import resnet18


class SpatialSoftmax(nn.Module):
    """Expected (x, y) image coordinates of each keypoint channel: (B, C, H, W) -> (B, 2K)."""

    def __init__(self, in_channels: int, num_keypoints: int):
        super().__init__()
        self.keypoints = nn.Conv2d(in_channels, num_keypoints, kernel_size=1)

    def forward(self, features: Tensor) -> Tensor:
        maps = self.keypoints(features)  # (B, K, H, W)
        b, k, h, w = maps.shape
        attention = maps.flatten(2).softmax(dim=-1)  # (B, K, H*W)
        ys, xs = torch.meshgrid(
            torch.linspace(-1, 1, h, device=maps.device, dtype=maps.dtype),
            torch.linspace(-1, 1, w, device=maps.device, dtype=maps.dtype),
            indexing="ij",
        )
        grid = torch.stack([xs.flatten(), ys.flatten()], dim=-1)  # (H*W, 2)
        return (attention @ grid).reshape(b, 2 * k)


class FiLMResNetEncoder(nn.Module):
    """(B, 3, H, W) images + (B, D) condition -> (B, D) view token."""

    def __init__(
        self,
        out_dim: int,
        cond_dim: int,
        norm_groups: int = 16,
        num_keypoints: int = 32,
        image_resize: int | None = None,
        weights_path: str | None = None,
        film: bool = True,
    ):
        super().__init__()
        net = resnet18(weights=None, norm_layer=lambda channels: nn.GroupNorm(norm_groups, channels))
        if weights_path is not None:
            load_local_resnet_weights(net, weights_path)
        self.stem = nn.Sequential(net.conv1, net.bn1, net.relu, net.maxpool)
        self.blocks = nn.ModuleList([*net.layer1, *net.layer2])
        # One (gamma, beta) generator per residual block: h = (1 + gamma) * h + beta. Zero-initialised, so
        # FiLM starts as the identity (the plain ResNet) and the text only steers what training finds useful.
        self.films = (nn.ModuleList([_zero_linear(cond_dim, 2 * block.conv2.out_channels) for block in self.blocks])
                      if film else None)
        self.pool = SpatialSoftmax(self.blocks[-1].conv2.out_channels, num_keypoints)
        self.project = nn.Linear(2 * num_keypoints, out_dim)
        self.image_resize = image_resize

    def forward(self, images: Tensor, condition: Tensor | None) -> Tensor:
        if self.image_resize is not None and images.shape[-1] != self.image_resize:
            images = F.interpolate(images, size=(self.image_resize, self.image_resize), mode="bilinear", antialias=True)
        # NCHW: with GroupNorm, channels-last activations were slower on CPU at every size and thread count
        # measured (benchmarks/vision_layout_speed.py).
        h = self.stem(images)
        for i, block in enumerate(self.blocks):
            h = block(h)
            if self.films is not None and condition is not None:
                gamma, beta = self.films[i](condition).chunk(2, dim=-1)  # (B, C) each
                h = (1 + gamma[..., None, None]) * h + beta[..., None, None]
        return self.project(self.pool(h))


def _zero_linear(in_dim: int, out_dim: int) -> nn.Linear:
    layer = nn.Linear(in_dim, out_dim)
    nn.init.zeros_(layer.weight)
    nn.init.zeros_(layer.bias)
    return layer


def load_local_resnet_weights(net: nn.Module, weights_path: str) -> None:
    """Load a local torchvision ResNet-18 state dict; BatchNorm running stats have no GroupNorm slot."""
    path = Path(weights_path)
    if not path.is_file():
        raise FileNotFoundError(f"vision_weights_path '{weights_path}' is not a file.")
    state = torch.load(path, map_location="cpu", weights_only=True)
    state = {k: v for k, v in state.items() if not k.endswith(("running_mean", "running_var", "num_batches_tracked"))}
    net.load_state_dict(state, strict=False)
