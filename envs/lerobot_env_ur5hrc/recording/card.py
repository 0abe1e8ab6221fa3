"""The dataset card (README.md in the dataset root): tasks, modes, profiles, features, windows and rates."""

from collections import Counter
from pathlib import Path

from lerobot.datasets.utils import create_lerobot_dataset_card

from .features import MODE_NAMES
from .manifest import MANIFEST_PATH, RecordingManifest

PAPER = "IDAGC: intent-driven adaptive generalized human-robot collaboration"
CARD_TAGS = ["ur5", "human-robot-collaboration", "simulation", "mujoco"]
CARD_LICENSE = "apache-2.0"


def _feature_rows(features: dict) -> list[str]:
    rows = ["| key | dtype | shape | content |", "|---|---|---|---|"]
    for key, ft in features.items():
        if key in ("timestamp", "frame_index", "episode_index", "index", "task_index"):
            continue
        content = (ft.get("info") or {}).get("content", "")
        names = ft.get("names")
        if not content and isinstance(names, list):
            content = ", ".join(names)
        rows.append(f"| `{key}` | {ft['dtype']} | {tuple(ft['shape'])} | {content} |")
    return rows


def card_description(manifest: RecordingManifest, features: dict) -> str:
    episodes = manifest.episodes
    frames_per_task = Counter()
    episodes_per_task = Counter(episode.task for episode in episodes)
    instructions = {}
    for episode in episodes:
        frames_per_task[episode.task] += episode.frames
        instructions.setdefault(episode.task, set()).add(episode.instruction)
    episodes_per_mode = Counter(mode for episode in episodes for mode in episode.modes)
    profiles = Counter(episode.human_profile for episode in episodes)

    lines = [
        "Simulated UR5 human-robot collaboration episodes recorded with `ur5hrc-record` "
        "(`lerobot_env_ur5hrc`): a scripted expert drives a 100 Hz Cartesian impedance controller "
        "through 10 Hz set-points while a scripted human guides the arm physically or directs it remotely.",
        "",
        f"- **Episodes:** {len(episodes)}; unsuccessful expert episodes dropped while recording: {manifest.dropped_episodes}",
        f"- **Seeds:** {manifest.seed} + attempt index; human profile option `{manifest.human_profile}`",
        f"- **Action noise (DART):** {manifest.action_noise} m std on the executed position set-point "
        "in physical interaction; "
        "`action` is always the expert's own",
        f"- **Settling:** {manifest.settle_steps} expert steps recorded after each success",
        "",
        "### Tasks",
        "",
        "| gym id | episodes | frames | instructions |",
        "|---|---|---|---|",
    ]
    for task in manifest.tasks:
        examples = sorted(instructions.get(task, ()))
        shown = "; ".join(f"“{text}”" for text in examples[:3]) + (" …" if len(examples) > 3 else "")
        lines.append(
            f"| `lerobot_env_ur5hrc/{task}` | {episodes_per_task[task]} | {frames_per_task[task]} | {shown} |"
        )
    lines += ["", "### Collaboration modes (`intent.mode`)", "", "| value | mode | episodes containing it |", "|---|---|---|"]
    lines += [f"| {value} | {name} | {episodes_per_mode[value]} |" for value, name in MODE_NAMES.items()]
    lines += ["", "### Human behaviour profiles", ""]
    lines += [f"- `{profile}`: {count} episodes" for profile, count in sorted(profiles.items())]
    lines += [
        "",
        "### Timing and frames",
        "",
        f"- One frame is one policy step at **{manifest.fps} Hz**; sensor and controller run at "
        f"**{manifest.sensor_rate_hz} Hz**.",
        f"- History windows `observation.force|motion|human`: **T_obs = {manifest.t_obs}** samples at "
        f"{manifest.sensor_rate_hz} Hz; future label `intent.future`: **T_fut = {manifest.t_fut}** samples.",
    ]
    lines += [f"- {what}: {frame}" for what, frame in manifest.frames.items()]
    lines += [
        "",
        "### Features",
        "",
        *_feature_rows(features),
        "",
        "`intent.*` are training labels, outside `observation.*`, so no policy takes them as inputs. "
        "`intent.future` of frame t is assembled from the `observation.human` windows of frames t+1 .. "
        f"t+{manifest.t_fut * manifest.fps // manifest.sensor_rate_hz} (`ur5hrc-annotate` recomputes it for any "
        "recording with that history); past the episode's end the last sample is held and "
        "`intent.future_mask` is 0.",
        "",
        f"Recording settings, per-episode task, profile, seed and modes: [{MANIFEST_PATH}]({MANIFEST_PATH}).",
    ]
    return "\n".join(lines)


def card_fields(manifest: RecordingManifest, features: dict) -> dict:
    """The template fields of the card, shared by the local README.md and `push_to_hub`."""
    return {"dataset_description": card_description(manifest, features), "paper": PAPER}


def write_dataset_card(root: Path, manifest: RecordingManifest, dataset_info, repo_id: str) -> None:
    """Render the card with LeRobot's template (the one `push_to_hub` uploads) and save it as README.md."""
    card = create_lerobot_dataset_card(
        tags=CARD_TAGS,
        dataset_info=dataset_info,
        license=CARD_LICENSE,
        repo_id=repo_id,
        **card_fields(manifest, dataset_info.features),
    )
    card.save(Path(root) / "README.md")
