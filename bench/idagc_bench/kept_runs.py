"""Finished training runs kept as small JSON files that can be committed (`idagc-report --kept-runs DIR`).

A CPU report trains nine runs of about an hour; a machine that keeps nothing but git between sessions never
holds them all. Each run's evaluation (per-episode outcomes) is kept here with what it depends on: the
training and evaluation flags, the seed, the train episodes, the recording's parameters and a hash of the
source code and versions it ran with. A later report takes it instead of training again only while all of
that is unchanged, and says which kept file it used; a change to the simulator or the policy retrains.
A run of the training seed keeps its WritingAssist episodes too, the one later stage that reads its checkpoint.
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import time
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from .results import commit
from .sizes import PAPER_ACTING_FLAGS, TRAIN_SEED, WRITING, RunSize, seed_row, slug, train_command

ENV_PACKAGE = "lerobot_env_ur5hrc"  # records the data and runs every evaluation
# The code a policy type's training runs besides LeRobot: IDAGC's whole package; for LeRobot's ACT, the
# bench's from-scratch patch and the column-only reads it borrows from the plugin.
POLICY_SOURCES = {"idagc": ("lerobot_policy_idagc",),
                  "act": ("idagc_bench.act_from_scratch", "lerobot_policy_idagc.lerobot_compat")}
VERSIONS = ("lerobot", "torch", "mujoco", "numpy")


def source_hash(module: str) -> str:
    """sha256 over a module's .py files (a package's, recursively), by path relative to it and content."""
    spec = importlib.util.find_spec(module)
    if spec is None or spec.origin is None:
        raise ModuleNotFoundError(f"cannot hash the source of {module!r}: it is not importable")
    origin = Path(spec.origin)
    root = origin.parent if spec.submodule_search_locations else origin
    files = sorted(root.rglob("*.py")) if root.is_dir() else [root]
    digest = hashlib.sha256()
    for path in files:
        digest.update(str(path.relative_to(root.parent)).encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


def version_of(package: str) -> str:
    try:
        return version(package)
    except PackageNotFoundError:
        return "absent"


def fingerprint(size: RunSize, method: str, seed: int, train_episodes: list[int]) -> dict:
    """Everything a run's evaluation depends on, as plain JSON; two runs with equal fingerprints are the
    same experiment (the recording and the evaluation's env seeds are deterministic)."""
    flags = size.train_flags(method)
    policy_type = flags[0].split("=", 1)[1]
    parts = {
        "train": {"command": train_command(method), "flags": flags, "steps": size.train_steps,
                  "batch_size": size.batch_size, "seed": seed, "episodes": train_episodes},
        "eval": {"tasks": list(size.tasks), "episodes": size.eval_episodes, "seed": size.eval_seed,
                 "episode_length": size.eval_episode_length, "image_size": size.image_size,
                 "paper_acting_flags": list(PAPER_ACTING_FLAGS) if size.acting_ablations else None,
                 "held_out_letter": size.held_out_letter if WRITING in size.tasks else None},
        "record": {"tasks": list(size.tasks), "episodes_per_task": size.episodes_per_task,
                   "seed": size.record_seed, "image_size": size.image_size, "action_noise": size.action_noise,
                   "settle_steps": size.settle_steps, "video": size.video},
        "code": {m: source_hash(m) for m in (ENV_PACKAGE, *POLICY_SOURCES[policy_type])},
        "versions": {p: version_of(p) for p in VERSIONS},
    }
    if seed == TRAIN_SEED and WRITING in size.tasks:  # these runs also write in closed loop (Figs. 7-8)
        parts["writing"] = {"seeds": size.phri_seeds_per_profile, "profiles": list(size.phri_profiles),
                            "max_steps": size.eval_episode_length}
    return parts


def path_of(kept: Path, method: str, seed: int) -> Path:
    return kept / f"{slug(seed_row(method, seed))}.json"


def load(kept: Path, method: str, seed: int, expected: dict) -> tuple[dict | None, str]:
    """(result, why): the kept result of this run ({"rows": ..., maybe "writing": ...}) where its fingerprint
    equals `expected`, else None and the fingerprint's parts that differ (or that nothing is kept)."""
    return load_file(path_of(kept, method, seed), expected, ("rows", "writing"))


def load_file(path: Path, expected: dict, fields: tuple[str, ...]) -> tuple[dict | None, str]:
    """(the kept entry's `fields`, why) where the file's fingerprint equals `expected`, else (None, why not)."""
    if not path.is_file():
        return None, f"nothing kept at {path}"
    entry = json.loads(path.read_text())
    differ = _differences(entry["fingerprint"], expected)
    if differ:
        return None, f"{path} was measured with other {', '.join(differ)}"
    result = {k: entry[k] for k in fields if k in entry}
    return result, f"{path}, measured at {entry['commit'][:12]} on {entry['measured_utc']}"


def _differences(kept: dict, expected: dict) -> list[str]:
    """The fingerprint's entries that differ, named part.entry (`train.steps`, `code.lerobot_env_ur5hrc`)."""
    differ = []
    for part in sorted({*kept, *expected}):
        a, b = kept.get(part), expected.get(part)
        if isinstance(a, dict) and isinstance(b, dict):
            differ += [f"{part}.{k}" for k in sorted({*a, *b}) if a.get(k) != b.get(k)]
        elif a != b:
            differ.append(part)
    return differ


def save(kept: Path, method: str, seed: int, expected: dict, result: dict) -> Path:
    """Keep one finished run's result under its fingerprint: {"rows": {row: stage_eval's results}} and, for
    TRAIN_SEED's runs, "writing" (its WritingAssist episodes)."""
    return save_file(path_of(kept, method, seed), expected, result, {"method": method, "seed": seed})


def save_file(path: Path, expected: dict, result: dict, name: dict | None = None) -> Path:
    """Write `result` with what it is (`name`), the commit, the time and `expected` as its fingerprint."""
    path.parent.mkdir(parents=True, exist_ok=True)
    entry = {**(name or {}), "commit": commit(), "measured_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
             "fingerprint": expected, **result}
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(entry, indent=1) + "\n")
    tmp.replace(path)  # a report killed mid-write leaves the old file or none, never half of one
    return path
