"""WritingAssist's spoken instruction reaches LeRobot: per frame in a real recording, per step in a vector env."""

import numpy as np
from lerobot.datasets.lerobot_dataset import LeRobotDataset
from lerobot.envs.factory import make_env

from lerobot_env_ur5hrc import make_expert
from lerobot_env_ur5hrc.lerobot_config import UR5HRCEnvConfig
from lerobot_env_ur5hrc.recording.record import RecordConfig, record
from lerobot_env_ur5hrc.tasks.writing_assist import INSTRUCTION, RETURN_INSTRUCTIONS


def test_the_recorder_writes_the_instruction_in_force_at_each_frame(tmp_path):
    root, repo_id = tmp_path / "writing", "local/writing_tiny"
    record(RecordConfig(tasks=["WritingAssist-v0"], episodes=1, root=root, repo_id=repo_id, image_size=32,
                        video=False))
    dataset = LeRobotDataset(repo_id, root=root)
    table = dataset.hf_dataset.select_columns(["task_index", "intent.mode"]).with_format("numpy")
    names = {int(index): task for task, index in zip(dataset.meta.tasks.index, dataset.meta.tasks.task_index)}
    texts = [names[int(index)] for index in table["task_index"]]
    modes = np.asarray(table["intent.mode"]).reshape(-1)
    assert texts[0] == INSTRUCTION and texts[-1] in RETURN_INSTRUCTIONS
    change = texts.index(texts[-1])
    assert texts[:change] == [INSTRUCTION] * change and set(texts[change:]) == {texts[-1]}  # one change
    # It comes after the writing (physical interaction), once the human has let go.
    assert modes[:change].tolist().count(2) > 10 and set(modes[change:].tolist()) == {0}
    assert dataset[change]["task"] == texts[-1] and dataset[change - 1]["task"] == INSTRUCTION


def test_lerobots_vector_env_reports_the_new_instruction_on_the_next_step():
    """lerobot-eval's rollout reads env.call("task_description") before every action."""
    cfg = UR5HRCEnvConfig(task="WritingAssist-v0", render_cameras=False)
    vec = make_env(cfg, n_envs=1)["ur5_hrc"][0]
    try:
        obs, _ = vec.reset(seed=[2])
        sub_env = vec.envs[0]
        expert = make_expert(sub_env)
        expert.reset()
        rules = sub_env.unwrapped.task_rules
        texts = [vec.call("task_description")[0]]
        for _ in range(cfg.episode_length or rules.max_episode_steps):
            action = expert({key: value[0] for key, value in obs.items()})
            obs, _, terminated, truncated, info = vec.step(action[None])
            if terminated[0] or truncated[0]:
                break
            texts.append(vec.call("task_description")[0])
            assert texts[-1] == rules.instruction  # the text in force after every step
        changes = [i for i in range(1, len(texts)) if texts[i] != texts[i - 1]]
        assert texts[0] == INSTRUCTION and texts[-1] in RETURN_INSTRUCTIONS and len(changes) == 1
        # LeRobot's factory autoresets on the terminal step: the outcome is in final_info.
        assert bool(info["final_info"]["is_success"][0])
    finally:
        vec.close()
