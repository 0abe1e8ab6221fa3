"""LeRobot's lerobot-train / lerobot-eval with ACT's ResNet built with trainable BatchNorm2d.

LeRobot's ACT builds its backbone with torchvision's FrozenBatchNorm2d, whose statistics and affine are
the pretrained weights' own. Without ImageNet weights (none can be had offline) every one of them is the
identity: the randomly initialised ResNet-18 trains with no normalisation at all. This is torchvision's
own from-scratch ResNet-18 (trainable BatchNorm2d) in its place; the rest of ACT is LeRobot's.

    python act_trainable_norm.py lerobot-train|lerobot-eval ARGS...
"""
import sys

import torch

import lerobot.policies.act.modeling_act as modeling_act

modeling_act.FrozenBatchNorm2d = torch.nn.BatchNorm2d

command, sys.argv = sys.argv[1], [sys.argv[1], *sys.argv[2:]]
if command == "lerobot-train":
    from lerobot.scripts.lerobot_train import main
elif command == "lerobot-eval":
    from lerobot.scripts.lerobot_eval import main
else:
    raise SystemExit(f"usage: {__file__} lerobot-train|lerobot-eval ARGS... (got {command!r})")
sys.exit(main())
