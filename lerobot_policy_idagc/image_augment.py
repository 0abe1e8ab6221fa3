"""Random-shift image augmentation for training (DrQ-v2, Yarats et al. 2021; BAKU trains with it too).

Each view is padded by `pad` pixels (edge replicated) and cropped back to its size at a random
integer offset, so the encoder cannot key on absolute pixel positions of fixed cameras, only on
spatial relations (gripper to target). Off by default: no gain measured at the CPU size
(`IDAGCConfig.image_shift_pad`).
"""

import torch
import torch.nn.functional as F
from torch import Tensor


def random_shift(images: Tensor, pad: int, generator: torch.Generator | None = None) -> Tensor:
    """(N, C, H, W) -> (N, C, H, W), each image shifted by its own offset in [-pad, pad]^2."""
    if pad <= 0:
        return images
    n, _, h, w = images.shape
    padded = F.pad(images, (pad, pad, pad, pad), mode="replicate")
    offsets = torch.randint(0, 2 * pad + 1, (n, 2), generator=generator).to(images.device)
    rows = torch.arange(h, device=images.device) + offsets[:, :1]  # (N, H)
    cols = torch.arange(w, device=images.device) + offsets[:, 1:]  # (N, W)
    batch = torch.arange(n, device=images.device).view(n, 1, 1)
    # Advanced indices around a slice put their dims first: (N, H, W, C).
    return padded[batch, :, rows.unsqueeze(-1), cols.unsqueeze(1)].permute(0, 3, 1, 2)
