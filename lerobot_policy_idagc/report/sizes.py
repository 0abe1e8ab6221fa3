"""Run sizes of `idagc-report`: one CPU-sized quick run, one GPU-sized full run, same commands."""

from dataclasses import dataclass, field

TASKS = ("PHRIObstacle-v0", "RemoteHandover-v0", "GuidedPlace-v0")


@dataclass(frozen=True)
class RunSize:
    name: str
    episodes_per_task: int
    image_size: int
    train_steps: int
    batch_size: int
    eval_episodes: int
    # lerobot-train --policy.* overrides; empty = the paper-sized defaults of IDAGCConfig.
    policy_overrides: dict = field(default_factory=dict)
    intent_epochs: int = 30
    record_seed: int = 0
    eval_seed: int = 100_000  # evaluation seeds never overlap the recorded ones


QUICK = RunSize(
    name="quick",
    episodes_per_task=6,
    image_size=64,
    train_steps=300,
    batch_size=16,
    eval_episodes=4,
    policy_overrides=dict(
        dim_model=64, n_layers=2, n_heads=4, dim_feedforward=128, head_hidden_dim=128,
        intent_dim=64, intent_heads=4, intent_past_layers=1, intent_future_layers=1, intent_decoder_layers=1,
        intent_dim_feedforward=128, latent_dim=16, spatial_softmax_keypoints=16, image_resize=64,
        force_spectrogram=False, force_conv_channels=32, optimizer_lr=3e-4,
    ),
    intent_epochs=15,
)

FULL = RunSize(
    name="full",
    episodes_per_task=100,
    image_size=128,
    train_steps=30_000,
    batch_size=64,
    eval_episodes=50,
)

SIZES = {s.name: s for s in (QUICK, FULL)}
