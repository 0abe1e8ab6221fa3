"""The intent-estimation test bed of a recorded dataset: X, Y and the groups the report slices by.

X is what the HIE and every baseline see (baselines/windows.py), Y the
`intent.future` label. Per-episode facts (human profile, frames where the
scripted human changed intent) come from the recorder's side file
`meta/ur5hrc_recording.json` when the dataset has one; a dataset without it
(a real robot's) is evaluated overall only.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..baselines.windows import intent_windows
from .frame_table import episode_split, load_columns

MANIFEST = Path("meta/ur5hrc_recording.json")
FPS = 10
AFTER_CHANGE_S = 1.0
KEYS = ["observation.human", "observation.force", "intent.future", "intent.future_mask",
        "intent.mode", "episode_index", "frame_index"]


@dataclass
class IntentSet:
    X: np.ndarray  # (N, T_obs, 12)
    Y: np.ndarray  # (N, T_fut, 6)
    mask: np.ndarray  # (N, T_fut)
    mode: np.ndarray  # (N,)
    episode: np.ndarray  # (N,)
    index: np.ndarray  # (N,) dataset row index, to fetch full frames for the policy
    profile: np.ndarray  # (N,) str, "" when unknown
    after_change: np.ndarray  # (N,) bool: within AFTER_CHANGE_S after an intent change

    def subset(self, keep: np.ndarray) -> "IntentSet":
        return IntentSet(**{name: getattr(self, name)[keep] for name in self.__dataclass_fields__})

    def __len__(self) -> int:
        return len(self.X)


def read_manifest(root: Path) -> dict | None:
    """The recorder's side file of the dataset at `root`, or None for a dataset it did not record."""
    path = Path(root) / MANIFEST
    return json.loads(path.read_text()) if path.is_file() else None


def _episode_facts(root: Path) -> dict[int, dict]:
    manifest = read_manifest(root) or {"episodes": []}
    return {e["episode_index"]: e for e in manifest["episodes"]}


def load_intent_set(root: str | Path) -> IntentSet:
    root = Path(root)
    cols = load_columns(root, KEYS)
    facts = _episode_facts(root)
    episode, frame = cols["episode_index"], cols["frame_index"]
    profile = np.array([facts.get(int(e), {}).get("human_profile", "") for e in episode])
    window = int(round(AFTER_CHANGE_S * FPS))
    after_change = np.zeros(len(episode), dtype=bool)
    for e in np.unique(episode):
        rows = episode == e
        for change in facts.get(int(e), {}).get("intent_change_frames", []):
            after_change |= rows & (frame >= change) & (frame < change + window)
    return IntentSet(
        X=intent_windows(cols["observation.human"], cols["observation.force"], cols["intent.mode"]),
        Y=cols["intent.future"].astype(np.float32),
        mask=cols["intent.future_mask"].astype(np.float32),
        mode=cols["intent.mode"].astype(np.int64),
        episode=episode,
        index=np.arange(len(episode)),
        profile=profile,
        after_change=after_change,
    )


def split(data: IntentSet, test_fraction: float = 0.2, seed: int = 0,
          held_out_profile: str | None = None) -> tuple[IntentSet, IntentSet]:
    """(train, test) by whole episodes; a held-out profile goes to test only and never to train."""
    test = episode_split(data.episode, test_fraction, seed)
    if held_out_profile:
        if held_out_profile not in set(data.profile):
            raise ValueError(f"profile {held_out_profile!r} is not in the dataset (has {sorted(set(data.profile))})")
        held = data.profile == held_out_profile
        return data.subset(~test & ~held), data.subset(test | held)
    return data.subset(~test), data.subset(test)
