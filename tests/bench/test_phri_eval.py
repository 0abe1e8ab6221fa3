"""The Fig. 5 comparison: the two baseline controllers in the real simulator, and the closed-loop run of all
three methods with a checkpoint made by the real `lerobot-train`."""

import json
import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import lerobot_env_ur5hrc  # noqa: F401  (registers the gym ids)
from idagc_bench.phri_controllers import AdmittanceController, RoleSwitchingController, measured_force
from idagc_bench.phri_eval import GYM_ID, plot_phri, run_phri_comparison
from idagc_bench.phri_eval import main as phri_main

BIN = Path(sys.executable).parent
SIDEWAYS = np.array([0.08, 0.0, 0.0])  # the path runs along y: a push along +x is off the robot's own path


def _pushed_env(seed: int = 100_000):
    """PHRIObstacle with the human redirected to pull the handle 8 cm sideways (+x) right after the reset."""
    env = gym.make(GYM_ID, human_profile="nominal", render_cameras=False)
    obs, _ = env.reset(seed=seed)
    sim, human = env.unwrapped.sim, env.unwrapped.task_rules.human
    human.redirect(sim.data.time, [sim.handle_pos + SIDEWAYS])
    return env, obs


def _displacement(controller, steps: int = 15) -> np.ndarray:
    env, obs = _pushed_env()
    controller.reset(env)
    start = obs["agent_pos"][7:10].copy()
    for _ in range(steps):
        obs, *_ = env.step(controller(obs))
    return obs["agent_pos"][7:10] - start


def test_vector_env_steps_through_an_autoreset():
    """lerobot-eval's batched envs stack the infos of an env that just reset with those of one that stepped."""
    envs = gym.vector.SyncVectorEnv([lambda n=n: gym.make(GYM_ID, render_cameras=False, max_episode_steps=n)
                                     for n in (1, 3)])
    obs, _ = envs.reset(seed=100_000)
    for _ in range(3):  # env 0 ends at every step and resets on the next
        obs, _, _, _, info = envs.step(np.stack([AdmittanceController()({k: v[i] for k, v in obs.items()})
                                                 for i in range(2)]))
    assert info["f_h_ticks"].shape == (2, 10, 3)
    envs.close()


def test_step_info_carries_the_steps_ten_controller_ticks():
    env = gym.make(GYM_ID, render_cameras=False)
    obs, info = env.reset(seed=100_000)
    assert info["f_h_ticks"].shape == (10, 3) and np.isnan(info["f_h_ticks"]).all()  # no tick has run yet
    for _ in range(3):
        obs, _, _, _, info = env.step(AdmittanceController()(obs))
    for key in ("f_h", "f_r", "ee_pos"):
        assert info[f"{key}_ticks"].shape == (10, 3)
        np.testing.assert_allclose(info[f"{key}_ticks"][-1], info[key], atol=1e-6)  # the last tick is the step's
    np.testing.assert_allclose(info["ee_pos_ticks"], obs["motion"][-10:, :3], atol=1e-6)
    assert np.linalg.norm(info["f_h_ticks"], axis=1).min() > 0  # coupled: the human pushes at every tick


def test_admittance_moves_the_ee_in_the_direction_of_the_applied_force():
    moved = _displacement(AdmittanceController())

    class HoldStill:  # stiff position hold: the arm yields only through the impedance controller's spring
        def reset(self, env):
            self.hold = None

        def __call__(self, obs):
            if self.hold is None:
                self.hold = np.concatenate([obs["agent_pos"][7:13], [0.0]]).astype(np.float32)
            return self.hold

    held = _displacement(HoldStill())
    along = moved @ SIDEWAYS / np.linalg.norm(SIDEWAYS)
    assert along > 0.05, f"admittance moved {moved} m, expected most of the human's 8 cm along +x"
    assert along > 0.9 * np.linalg.norm(moved)  # in the push's direction, not elsewhere
    assert along > 2.5 * (held @ SIDEWAYS / np.linalg.norm(SIDEWAYS))  # and much farther than a stiff hold


def test_role_switching_follows_a_push_and_leads_again_after_release():
    env, obs = _pushed_env()
    controller = RoleSwitchingController()
    controller.reset(env)
    sim, human, target = env.unwrapped.sim, env.unwrapped.task_rules.human, env.unwrapped.task_rules.target
    roles, forces, distances = [], [], []

    def step(obs):
        forces.append(float(np.linalg.norm(measured_force(obs))))
        obs, *_ = env.step(controller(obs))
        roles.append(controller.role)
        distances.append(float(np.linalg.norm(obs["agent_pos"][7:10] - target)))
        return obs

    for _ in range(12):
        obs = step(obs)
    assert roles[0] == "leader" and "follower" in roles, roles  # the human pulls sideways: follow
    human.release(sim.data.time)  # let go: no force on the handle any more
    released_at = len(roles)
    for _ in range(controller.hold_steps + 10):
        obs = step(obs)
    after = roles[released_at:]
    assert after[-1] == "leader" and "follower" not in after[after.index("leader"):], after
    assert distances[released_at + after.index("leader")] - distances[-1] > 0.05  # leading: toward the target
    # Every switch back to leader came after a hold time of forces below the threshold.
    for i in range(1, len(roles)):
        if roles[i - 1] == "follower" and roles[i] == "leader":
            quiet = forces[i - controller.hold_steps + 1: i + 1]
            assert len(quiet) == controller.hold_steps and max(quiet) <= controller.switch_force, (i, forces)


def test_role_switching_without_a_target_position_is_a_clear_error():
    env = gym.make("lerobot_env_ur5hrc/RemoteHandover-v0", render_cameras=False)
    env.reset(seed=100_000)
    with pytest.raises(ValueError, match="no target position"):
        RoleSwitchingController().reset(env)


@pytest.fixture(scope="module")
def tiny_checkpoint(recorded_dataset, tiny_train_flags, tmp_path_factory) -> Path:
    """10 steps of a tiny IDAGC by the real lerobot-train on the session's simulator recording."""
    repo_id, root = recorded_dataset
    output_dir = tmp_path_factory.mktemp("phri_train") / "run"
    args = [str(BIN / "lerobot-train"), "--policy.type=idagc", f"--dataset.repo_id={repo_id}",
            f"--dataset.root={root}", f"--output_dir={output_dir}", "--policy.push_to_hub=false", "--num_workers=0",
            "--batch_size=4", "--steps=10", "--save_freq=10", "--log_freq=5", "--wandb.enable=false",
            *tiny_train_flags]
    env = {**os.environ, "OMP_NUM_THREADS": "1", "HF_HUB_OFFLINE": "1", "MUJOCO_GL": "egl"}
    result = subprocess.run(args, capture_output=True, text=True, timeout=300, env=env)
    assert result.returncode == 0, result.stderr[-3000:]
    return output_dir / "checkpoints" / "last" / "pretrained_model"


@pytest.fixture(scope="module")
def comparison(tiny_checkpoint, tmp_path_factory) -> dict:
    """The comparison through its command line, read back from the JSON it writes."""
    out = tmp_path_factory.mktemp("phri") / "phri.json"
    assert phri_main([str(tiny_checkpoint), "--seeds", "100001", "--profiles", "hesitant", "--max-steps", "25",
                      "--with-expert", "--out", str(out)]) == 0
    return json.loads(out.read_text())


def test_closed_loop_comparison_of_all_three_methods_gives_finite_metrics(comparison):
    json.dumps(comparison, allow_nan=False)  # standard JSON, no NaN
    assert comparison["seeds"] == [100_001] and "--max-steps 25" in comparison["command"]
    rows = {(r["method"], r["profile"]): r for r in comparison["rows"]}
    methods = ["IDAGC", "IDAGC without intent set-point (0.1 s)", "IDAGC without compliance (500 N/m)",
               "IDAGC without newest chunk (ensemble)", "IDAGC, paper acting (ensemble, action head's set-points)",
               "full-time admittance", "role switching", "expert (privileged)"]
    assert set(rows) == {(m, p) for m in methods for p in ("hesitant", "all")}
    for method in methods:
        row = rows[(method, "hesitant")]
        assert row["episodes"] == 1 and row["success_rate"] in (0.0, 1.0)
        for key in ("theta_deg", "i_asst_n", "mu", "w_j", "w_pos_j"):
            assert row[key] is not None and np.isfinite(row[key]), (method, key, row)
        assert 0.0 <= row["theta_deg"] <= 180.0 and 0.0 <= row["mu"] <= 1.0
        trace = comparison["traces"][method]
        assert trace["seed"] == 100_001
        n_ticks = len(trace["time_s"])
        assert len(trace["theta_deg"]) == len(trace["i_asst_n"]) == len(trace["mode"]) == n_ticks
        episode = next(e for e in comparison["episodes"] if e["method"] == method)
        assert n_ticks == 10 * episode["steps"]  # 100 Hz: ten controller ticks per env step


def test_acting_variants_can_be_left_out(tiny_checkpoint):
    result = run_phri_comparison(tiny_checkpoint, seeds=[100_002], profiles=["nominal"], progress=False, max_steps=3,
                                 acting_variants=False)
    assert {r["method"] for r in result["rows"]} == {"IDAGC", "full-time admittance", "role switching"}


def test_policy_runner_names_what_the_observation_lacks(tiny_checkpoint):
    from idagc_bench.policy_runner import PolicyRunner

    runner = PolicyRunner(tiny_checkpoint)
    env = gym.make(GYM_ID, render_cameras=False)
    obs, _ = env.reset(seed=100_000)
    with pytest.raises(ValueError, match="observation.images.front"):
        runner(obs, env.unwrapped.task_description)


def test_held_out_seeds_are_enforced(tiny_checkpoint):
    with pytest.raises(ValueError, match="held-out seeds"):
        run_phri_comparison(tiny_checkpoint, seeds=[3], profiles=["nominal"], progress=False)
    with pytest.raises(ValueError, match="unknown human_profile"):
        run_phri_comparison(tiny_checkpoint, seeds=[100_000], profiles=["sleepy"], progress=False)
    with pytest.raises(SystemExit):  # argparse: "seeds must be START:STOP or one integer"
        phri_main([str(tiny_checkpoint), "--seeds", "100000-100010"])


def test_plot_phri_writes_a_png(comparison, tmp_path):
    path = plot_phri(comparison["traces"], tmp_path / "fig" / "phri.png")
    data = path.read_bytes()
    assert path == tmp_path / "fig" / "phri.png" and data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def test_policy_runner_config_overrides_switch_inference_only_fields(tiny_checkpoint):
    from idagc_bench.policy_runner import PolicyRunner

    runner = PolicyRunner(tiny_checkpoint, config_overrides={"acting.intent_setpoint_lookahead_s": 0.15})
    assert runner.policy.config.acting.intent_setpoint_lookahead_s == 0.15
    with pytest.raises(AttributeError, match="no field 'not_a_field'"):
        PolicyRunner(tiny_checkpoint, config_overrides={"not_a_field": 1})
    with pytest.raises(AttributeError, match="no field 'acting.not_a_field'"):
        PolicyRunner(tiny_checkpoint, config_overrides={"acting.not_a_field": 1})
