"""`idagc-train-act`: `lerobot-train` for LeRobot's ACT trained from scratch, as the report's ACT row.

LeRobot's ACT builds its ResNet with torchvision's FrozenBatchNorm2d, which keeps a pretrained network's
statistics and affine. Without pretrained weights (`--policy.pretrained_backbone_weights=null`: none can be
had offline) each of them is the identity, and the random ResNet-18 trains with no normalisation at all.
Here it has torchvision's trainable BatchNorm2d instead, as a ResNet trained from scratch does. In eval mode
a BatchNorm2d computes what a FrozenBatchNorm2d holding its statistics does, and LeRobot loads weights
non-strictly, so the stock `lerobot-eval` runs the checkpoint as trained.

Chunk reads are column-only, as in IDAGC's training (`lerobot_policy_idagc.lerobot_compat`): the same
tensors without decoding every chunk row's camera images, so the two pay a like data cost per step.
"""

import sys

import torch


def main() -> int:
    import lerobot.policies.act.modeling_act as modeling_act
    from lerobot.scripts import lerobot_train

    from lerobot_policy_idagc.lerobot_compat import use_column_reads

    modeling_act.FrozenBatchNorm2d = torch.nn.BatchNorm2d  # the name ACTPolicy's backbone is built with
    use_column_reads()
    sys.argv[0] = "lerobot-train"
    return lerobot_train.main()


if __name__ == "__main__":
    sys.exit(main())
