"""What `idagc-report` trains and how big: one CPU-sized quick run, one GPU-sized full run, same commands."""

import re
from dataclasses import dataclass, field, replace

TASKS = ("PHRIObstacle-v0", "RemoteHandover-v0", "GuidedPlace-v0")
WRITING = "WritingAssist-v0"  # all three modes in one episode (the paper's Figs. 7-8)
HELD_OUT_LETTER_ROW = "IDAGC, held-out letter"

# Method -> lerobot-train flags, all on the same data, steps and batch (the paper's Table I comparison).
METHODS = {
    "IDAGC": ["--policy.type=idagc"],
    "IDAGC no HIE": ["--policy.type=idagc", "--policy.use_intent=false", "--policy.extras.use_track_token=false",
                     "--policy.acting.intent_setpoint_lookahead_s=null"],
    "IDAGC no force": ["--policy.type=idagc", "--policy.use_force=false", "--policy.acting.compliance_stiffness=null"],
    "IDAGC without FiLM": ["--policy.type=idagc", "--policy.use_film=false"],
    # BAKU (Haldar et al. 2024): FiLM ResNet-18 + MiniLM + GPT trunk + MLP head, chunking with temporal
    # ensembling; that is IDAGC without the HIE, the track token, force, the mode head and the goal head.
    "BAKU": ["--policy.type=idagc", "--policy.use_intent=false", "--policy.use_force=false",
             "--policy.use_mode_head=false", "--policy.extras.use_track_token=false",
             "--policy.acting.intent_setpoint_lookahead_s=null", "--policy.acting.compliance_stiffness=null",
             "--policy.acting.newest_chunk_in_physical=false", "--policy.extras.goal_weight=0"],
    # LeRobot's ACT, with IDAGC's chunk and ensembling; no ImageNet weights offline, so its ResNet trains its
    # BatchNorm (TRAIN_COMMANDS).
    "ACT": ["--policy.type=act", "--policy.pretrained_backbone_weights=null", "--policy.chunk_size=10",
            "--policy.n_action_steps=1", "--policy.temporal_ensemble_coeff=0.01"],
}


# The command that trains a method where it is not `lerobot-train`; every method evaluates with `lerobot-eval`.
TRAIN_COMMANDS = {"ACT": "idagc-train-act"}


def train_command(method: str) -> str:
    return TRAIN_COMMANDS.get(method, "lerobot-train")


ABLATIONS = ("BAKU", "IDAGC no HIE", "IDAGC no force", "IDAGC without FiLM")


# IDAGC's checkpoint evaluated again with its acting switches of physical interaction off (the paper's
# temporal ensemble of the action head's set-points): what the defaults do to success.
PAPER_ACTING_ROW = "IDAGC, paper acting"
PAPER_ACTING = {"acting.intent_setpoint_lookahead_s": None, "acting.compliance_stiffness": None,
                "acting.newest_chunk_in_physical": False}


def policy_flags(overrides: dict) -> list[str]:
    """{field: value} as lerobot-train / lerobot-eval flags (bools lower-case, None as null); a nested field
    is named with dots (`acting.compliance_stiffness`)."""
    return [f"--policy.{k}={'null' if v is None else str(v).lower() if isinstance(v, bool) else v}"
            for k, v in overrides.items()]


PAPER_ACTING_FLAGS = tuple(policy_flags(PAPER_ACTING))


TRAIN_SEED = 1000  # lerobot-train --seed of every method's run


def seed_row(method: str, seed: int) -> str:
    """The table row of `method` trained with `seed`: its own name for TRAIN_SEED, else named after the seed."""
    return method if seed == TRAIN_SEED else f"{method} (seed {seed})"


def slug(method: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", method.lower()).strip("_")


@dataclass(frozen=True)
class RunSize:
    name: str
    methods: tuple[str, ...]
    episodes_per_task: int
    image_size: int
    train_steps: int
    batch_size: int
    eval_episodes: int
    video: bool
    # Environments stepped side by side per lerobot-eval batch: one policy call serves all of them (ACT's
    # evaluation ran 3.3x faster at 5 than at 1 on 2 cores); must divide eval_episodes.
    eval_batch_size: int
    # --policy.* overrides per policy type; empty = the paper-sized defaults.
    overrides: dict = field(default_factory=dict)
    intent_epochs: int = 30  # the most an intent predictor trains; it stops once its validation loss stalls
    eval_episode_length: int | None = None  # None: each task's own limit
    # torch threads of lerobot-train on CPU, and of the in-process stages after it (None: the caller's
    # OMP_NUM_THREADS, else 1). Tiny models train fastest on one; the CPU-sized IDAGC updated in 0.30 s on
    # 2 threads vs 0.48 s on 1 (batch 24, idle 2 cores).
    train_threads: int | None = None
    # IDAGC also acts with its physical-interaction switches off: PAPER_ACTING_ROW in lerobot-eval (three more
    # runs) and the switches one at a time in the pHRI stage (four more closed-loop rows).
    acting_ablations: bool = True
    phri_seeds_per_profile: int = 10  # closed-loop PHRIObstacle episodes per human profile and method
    phri_profiles: tuple[str, ...] = ("nominal", "hesitant", "aggressive", "oscillatory", "conflicting")
    record_seed: int = 0
    # Recorded (episodes_per_task each), trained on and evaluated. Recording a failing task twice helped
    # neither PHRIObstacle nor WritingAssist (docs/design.md, section 17).
    tasks: tuple[str, ...] = TASKS
    # WritingAssist's letter that no recording holds, evaluated as its own row (lerobot-eval --env.letters).
    held_out_letter: str | None = None
    # m: DART noise on the recording expert's executed set-points, so the data shows recoveries (ur5hrc-record)
    action_noise: float = 0.01
    settle_steps: int = 0  # expert steps recorded after each success (ur5hrc-record --settle-steps)
    eval_seed: int = 100_000  # evaluation seeds never overlap the recorded ones
    # Human profile whose episodes no policy or baseline trains on: Table II's generalisation slice.
    held_out_profile: str | None = "hesitant"
    # More lerobot-train seeds of every method, each its own row ("IDAGC (seed N)") on the same data: the
    # run-to-run spread that the comparisons of Table I must exceed to mean anything.
    repeat_seeds: tuple[int, ...] = ()
    # IDAGC's intermediate checkpoints evaluated for the training curve, with this many episodes per task each.
    curve_checkpoints: int = 3
    curve_episodes: int = 10
    # lerobot-train --save_freq (None: train_steps / curve_checkpoints): an interrupted run resumes from its
    # last checkpoint; those off the curve are deleted when the run ends.
    checkpoint_every: int | None = None
    parallel_runs: int = 1  # training runs side by side on CPU, one thread each
    # lerobot-eval runs side by side within one training run's evaluation (one thread each): where a
    # single training runs, its evaluations would otherwise leave a core idle.
    parallel_evals: int = 1

    def __post_init__(self):
        if TRAIN_SEED in self.repeat_seeds or len(set(self.repeat_seeds)) != len(self.repeat_seeds):
            raise ValueError(f"size {self.name!r}: repeat_seeds {self.repeat_seeds} must be distinct and differ "
                             f"from the training seed {TRAIN_SEED}")
        if self.curve_checkpoints < 1 or (self.curve_checkpoints > 1 and self.curve_episodes % min(
                self.eval_batch_size, self.curve_episodes)):
            raise ValueError(f"size {self.name!r}: curve_checkpoints must be >= 1 and eval_batch_size must divide "
                             f"curve_episodes {self.curve_episodes}")
        if self.train_steps % self.curve_checkpoints:
            raise ValueError(f"size {self.name!r}: curve_checkpoints {self.curve_checkpoints} must divide "
                             f"train_steps {self.train_steps}")
        if (self.train_steps // self.curve_checkpoints) % self.save_every:
            raise ValueError(f"size {self.name!r}: checkpoint_every {self.checkpoint_every} must divide the curve's "
                             f"interval {self.train_steps // self.curve_checkpoints}")
        if self.eval_episodes % self.eval_batch_size:
            raise ValueError(f"size {self.name!r}: eval_batch_size {self.eval_batch_size} must divide "
                             f"eval_episodes {self.eval_episodes} (lerobot-eval drops the remainder)")

    @property
    def save_every(self) -> int:
        return self.checkpoint_every or self.train_steps // self.curve_checkpoints

    @property
    def train_seeds(self) -> tuple[int, ...]:
        return (TRAIN_SEED, *self.repeat_seeds)

    def with_ablations(self) -> "RunSize":
        """This size with the ablation rows of Table I added after its methods (idagc-report --ablations)."""
        return replace(self, methods=(*self.methods, *(m for m in ABLATIONS if m not in self.methods)))

    def train_flags(self, method: str) -> list[str]:
        flags = METHODS[method]
        policy_type = flags[0].split("=", 1)[1]
        return [*flags, *policy_flags(self.overrides.get(policy_type, {}))]


QUICK = RunSize(
    name="quick",
    methods=("IDAGC",),  # the whole story within README's 15-minute budget; comparisons from --size cpu up
    # Recording is cheap and more episodes lifted every task (docs/experiments/2026-12-18-quick-size.md).
    episodes_per_task=40,
    image_size=64,
    # As many steps as the 15 minutes leave; the small model learns faster at lr 1e-3 than at the paper-sized
    # 3e-4 (docs/experiments/2026-12-21-quick-recipe.md).
    train_steps=2000,
    batch_size=16,
    eval_episodes=10,
    video=False,
    eval_batch_size=5,
    overrides={
        "idagc": dict(
            dim_model=64, n_layers=2, n_heads=4, dim_feedforward=128, head_hidden_dim=128,
            intent_dim=64, intent_heads=4, intent_past_layers=1, intent_future_layers=1, intent_decoder_layers=1,
            intent_dim_feedforward=128, latent_dim=16, spatial_softmax_keypoints=16,
            force_spectrogram=False, force_conv_channels=32, optimizer_lr=1e-3,
        ),
    },
    # The HIE alone and the torch baselines' training are most of the intent stage: a demonstration within
    # the 15 minutes; the intent tables mean something from --size cpu up.
    intent_epochs=3,
    train_threads=2,  # the one training of the run: 2 threads update the model faster than 1
    parallel_evals=2,
    curve_checkpoints=1,  # within the 15-minute budget: the last checkpoint only
    acting_ablations=False,  # the 15-minute budget: IDAGC as it acts by default only
    phri_seeds_per_profile=1,
    held_out_profile=None,  # every episode trains: the quick run must end with a policy that works
)

# 1 s of the expert at rest after each success: the CPU-sized IDAGC trained without it sailed past B in
# 6 of 12 diagnosed PHRIObstacle episodes (nominal human; no demonstration ever stopped there), with it in
# none. lerobot-eval success is mixed: 48 -> 54 / 88 -> 94 / 24 -> 34 % on one recording, 40 / 96 / 60
# -> 24-36 / 68-70 / 44-66 % (two seeds) on another, where zero-init FiLM then scored 32-50 / 66-96 / 38-52 %
# (README, CPU runs 2-4): within the spread of training seeds.
SETTLE_STEPS = 10

# What the sizes that compare methods share: settled recordings, three IDAGC training seeds (the spread a
# difference must exceed), every task, and the held-out letter as its own row.
COMPARED = dict(settle_steps=SETTLE_STEPS, repeat_seeds=(1001, 1002), tasks=(*TASKS, WRITING), held_out_letter="K")

# IDAGC, ACT and BAKU with three seeds each on 2 CPU cores: 2400 steps took 36-39 min with two trainings side
# by side, so 4800 steps is about an hour each; an interrupted report resumes each run from its last checkpoint.
CPU = RunSize(
    name="cpu",
    methods=("IDAGC", "ACT", "BAKU"),
    episodes_per_task=40,
    image_size=64,
    train_steps=4800,
    batch_size=24,
    eval_episodes=50,
    video=False,
    eval_batch_size=10,
    overrides={
        "idagc": dict(dim_model=128, n_layers=4, n_heads=4, dim_feedforward=512, head_hidden_dim=256,
                      intent_dim=128, intent_heads=4, intent_dim_feedforward=256, latent_dim=32,
                      spatial_softmax_keypoints=32, force_spectrogram=False, optimizer_lr=3e-4),
        "act": dict(dim_model=128, n_heads=4, dim_feedforward=512, n_encoder_layers=4, n_vae_encoder_layers=2,
                    optimizer_lr=3e-4, optimizer_lr_backbone=3e-4),
    },
    intent_epochs=100,  # at most: each intent predictor stops once its validation loss stalls
    phri_seeds_per_profile=4,
    parallel_runs=2,
    checkpoint_every=400,
    **COMPARED,
)

FULL = RunSize(
    name="full",
    methods=tuple(METHODS),
    episodes_per_task=100,
    image_size=128,
    train_steps=30_000,
    batch_size=64,
    eval_episodes=50,
    video=True,
    eval_batch_size=10,
    **COMPARED,
)

# Seconds-sized, for the report command's own test: proves every stage and file, measures nothing.
SMOKE = RunSize(
    name="smoke",
    methods=("IDAGC",),
    episodes_per_task=2,
    image_size=32,
    train_steps=4,
    batch_size=4,
    eval_episodes=2,
    video=False,
    eval_batch_size=2,
    overrides={
        "idagc": dict(dim_model=32, n_layers=1, n_heads=2, dim_feedforward=64, head_hidden_dim=64, intent_dim=32,
                      intent_heads=2, intent_past_layers=1, intent_future_layers=1, intent_decoder_layers=1,
                      intent_dim_feedforward=64, latent_dim=8, spatial_softmax_keypoints=8, force_spectrogram=False,
                      force_conv_channels=16),
    },
    intent_epochs=1,
    curve_checkpoints=2,
    curve_episodes=2,
    checkpoint_every=1,  # every step saved, those off the curve deleted at the end
    parallel_runs=2,  # the two seeds train side by side, as at the CPU size
    tasks=(*TASKS, WRITING),
    held_out_letter="K",
    eval_episode_length=5,
    phri_seeds_per_profile=1,
    phri_profiles=("nominal",),
    held_out_profile="aggressive",  # one of the six recorded episodes' profiles, so the held-out path runs
)

SIZES = {s.name: s for s in (QUICK, CPU, FULL, SMOKE)}
