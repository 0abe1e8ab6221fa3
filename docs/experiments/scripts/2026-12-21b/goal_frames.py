"""PHRIObstacle's frames and their goal B in the CPU report's recording, for the two goal probes."""
import json
from pathlib import Path

import numpy as np
from lerobot.datasets.lerobot_dataset import LeRobotDataset

PHRI_INSTRUCTION = "move with me to the magenta goal"


def goal_frames(out: Path) -> tuple[LeRobotDataset, dict]:
    """(the recording under OUT/data, {"train": (frame indices, B per frame (N, 3)), "test": ...}): the split's
    train episodes, and its test plus held-out-profile episodes. B is the episode's last EE position: the
    expert ends and settles there."""
    data = LeRobotDataset("local/ur5hrc_report", root=out / "data")
    split = json.loads((out / "split.json").read_text())
    tasks = data.meta.tasks
    phri = {int(i) for t, i in zip(tasks.index, tasks["task_index"]) if t.startswith(PHRI_INSTRUCTION)}

    def frames(episode_ids):
        index, goal = [], []
        for e in episode_ids:
            start, end = int(data.meta.episodes[e]["dataset_from_index"]), int(data.meta.episodes[e]["dataset_to_index"])
            if int(data.hf_dataset[start]["task_index"]) in phri:
                index += range(start, end)
                goal += [np.asarray(data.hf_dataset[end - 1]["observation.state"])[7:10]] * (end - start)
        return index, np.array(goal)

    return data, {"train": frames(split["train_episodes"]),
                  "test": frames(split["test_episodes"] + split["held_out_episodes"])}
