"""The intent-estimation test bed of a recorded dataset: X, Y and the groups the report slices by.

X is what the HIE and every baseline see (the policy's eq. 1 gating, `intent_windows`), Y the
`intent.future` label, `plan` the scripted human's own plan where the recorder stored it (the oracle's input,
never a predictor's). Per-episode facts (human profile, frames where the
scripted human changed intent) come from the recorder's side file
`meta/ur5hrc_recording.json` when the dataset has one; a dataset without it
(a real robot's) is evaluated overall only.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from lerobot_policy_idagc.frames import sensor_to_base
from lerobot_policy_idagc.intent import gated_intent_input

from .frame_table import episode_split, has_feature, load_columns

MANIFEST = Path("meta/ur5hrc_recording.json")
FPS = 10
AFTER_CHANGE_S = 1.0
KEYS = ["observation.human", "observation.force", "observation.state", "intent.future", "intent.future_mask",
        "intent.mode", "episode_index", "frame_index"]
# The recorder's privileged column (lerobot_env_ur5hrc.recording.features.PLAN_KEY), named here so that reading a
# dataset does not import the simulator.
PLAN_KEY = "privileged.human_plan"
EE_ROTVEC = slice(10, 13)  # observation.state's ee_rx, ee_ry, ee_rz (docs/data_contract.md)


@dataclass
class IntentSet:
    X: np.ndarray  # (N, T_obs, 12)
    Y: np.ndarray  # (N, T_fut, 6)
    mask: np.ndarray  # (N, T_fut)
    mode: np.ndarray  # (N,)
    episode: np.ndarray  # (N,)
    index: np.ndarray  # (N,) dataset row index, to fetch full frames for the policy
    profile: np.ndarray  # (N,) str, "" when unknown
    task: np.ndarray  # (N,) str, the recorded task (e.g. "PHRIObstacle-v0"), "" when unknown
    after_change: np.ndarray  # (N,) bool: within AFTER_CHANGE_S after an intent change
    since_change_s: np.ndarray | None = None  # (N,) s since the episode's latest intent change, NaN before any
    plan: np.ndarray | None = None  # (N, T_fut, 3) the scripted human's plan (privileged); None when not recorded

    def subset(self, keep: np.ndarray) -> "IntentSet":
        return IntentSet(**{name: None if getattr(self, name) is None else getattr(self, name)[keep]
                            for name in self.__dataclass_fields__})

    def of_episodes(self, episodes) -> "IntentSet":
        return self.subset(np.isin(self.episode, np.asarray(episodes, dtype=np.int64)))

    def __len__(self) -> int:
        return len(self.X)


def intent_windows(human, force, mode, rotvec) -> np.ndarray:
    """(N, T_obs, 6) human and sensor-frame force windows, (N,) modes and (N, 3) EE rotation vectors -> X
    (N, T_obs, 12), the force in the base frame and gated, as the policy's HIE sees it."""
    as_tensor = lambda a: torch.as_tensor(np.asarray(a, np.float32))  # noqa: E731
    mode = torch.as_tensor(np.asarray(mode).reshape(-1).astype(np.int64))
    base = sensor_to_base(as_tensor(force), as_tensor(rotvec))
    return gated_intent_input(mode, as_tensor(human), base).numpy()


def read_manifest(root: Path) -> dict | None:
    """The recorder's side file of the dataset at `root`, or None for a dataset it did not record."""
    path = Path(root) / MANIFEST
    return json.loads(path.read_text()) if path.is_file() else None


def _episode_facts(root: Path) -> dict[int, dict]:
    manifest = read_manifest(root) or {"episodes": []}
    return {e["episode_index"]: e for e in manifest["episodes"]}


def load_intent_set(root: str | Path) -> IntentSet:
    root = Path(root)
    with_plan = has_feature(root, PLAN_KEY)
    cols = load_columns(root, KEYS + [PLAN_KEY] * with_plan)
    facts = _episode_facts(root)
    episode, frame = cols["episode_index"], cols["frame_index"]
    profile = np.array([facts.get(int(e), {}).get("human_profile", "") for e in episode])
    task = np.array([facts.get(int(e), {}).get("task", "") for e in episode])
    window = int(round(AFTER_CHANGE_S * FPS))
    after_change = np.zeros(len(episode), dtype=bool)
    since_change = np.full(len(episode), np.nan)
    for e in np.unique(episode):
        rows = episode == e
        for change in sorted(facts.get(int(e), {}).get("intent_change_frames", [])):
            after_change |= rows & (frame >= change) & (frame < change + window)
            since_change = np.where(rows & (frame >= change), (frame - change) / FPS, since_change)
    return IntentSet(
        X=intent_windows(cols["observation.human"], cols["observation.force"], cols["intent.mode"],
                         cols["observation.state"][:, EE_ROTVEC]),
        Y=cols["intent.future"].astype(np.float32),
        mask=cols["intent.future_mask"].astype(np.float32),
        mode=cols["intent.mode"].astype(np.int64),
        episode=episode,
        index=np.arange(len(episode)),
        profile=profile,
        task=task,
        after_change=after_change,
        since_change_s=since_change,
        plan=cols[PLAN_KEY].astype(np.float32) if with_plan else None,
    )


def episode_profiles(root: str | Path) -> dict[int, str]:
    """{episode index: human profile, "" when unknown} of every episode of the dataset at `root`."""
    episodes = np.unique(load_columns(root, ["episode_index"])["episode_index"])
    facts = _episode_facts(Path(root))
    return {int(e): facts.get(int(e), {}).get("human_profile", "") for e in episodes}


def split_episodes(profiles: dict[int, str], test_fraction: float = 0.2, seed: int = 0,
                   held_out_profile: str | None = None) -> dict:
    """The run's one split, by whole episodes: a seeded `test_fraction` of the other profiles' episodes to test,
    the rest to train, and every episode of `held_out_profile` to neither (its own evaluation slice)."""
    held = sorted(e for e, p in profiles.items() if held_out_profile and p == held_out_profile)
    rest = np.array(sorted(set(profiles) - set(held)), dtype=np.int64)
    if len(rest) < 2:  # one episode to train on, one to test on
        raise ValueError(f"{len(profiles)} episodes, {len(held)} of them of the held-out profile "
                         f"{held_out_profile!r}: at least 2 others are needed (record more, or hold out no profile)")
    test = episode_split(rest, test_fraction, seed)
    return {"train_episodes": rest[~test].tolist(), "test_episodes": rest[test].tolist(),
            "held_out_profile": held_out_profile, "held_out_episodes": held,
            "test_fraction": test_fraction, "seed": seed}
