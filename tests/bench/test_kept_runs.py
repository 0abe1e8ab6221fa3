"""A kept run is reused only while everything it was measured with is unchanged."""

import json
from dataclasses import replace

import pytest

from idagc_bench import kept_runs
from idagc_bench.sizes import CPU, TRAIN_SEED

RESULT = {"rows": {"ACT (seed 1001)": {"PHRIObstacle-v0": {"success": 50.0, "progress": 60.0, "episodes": 2,
                                                          "episode_successes": [1, 0]}}}}


def test_the_source_hash_follows_the_code(tmp_path, monkeypatch):
    package = tmp_path / "hashed_pkg"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "model.py").write_text("WIDTH = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    before = kept_runs.source_hash("hashed_pkg")
    assert kept_runs.source_hash("hashed_pkg") == before
    (package / "model.py").write_text("WIDTH = 2\n")
    assert kept_runs.source_hash("hashed_pkg") != before
    with pytest.raises(ModuleNotFoundError, match="not importable"):
        kept_runs.source_hash("no_such_package_here")


def test_a_run_is_taken_back_only_with_its_own_fingerprint(tmp_path):
    expected = kept_runs.fingerprint(CPU, "ACT", 1001, [0, 1, 2])
    assert set(expected["code"]) == {"lerobot_env_ur5hrc", "idagc_bench.act_from_scratch",
                                     "lerobot_policy_idagc.lerobot_compat"}  # IDAGC's changes keep ACT's runs
    path = kept_runs.save(tmp_path, "ACT", 1001, expected, RESULT)
    assert json.loads(path.read_text())["rows"] == RESULT["rows"]
    result, why = kept_runs.load(tmp_path, "ACT", 1001, expected)
    assert result == RESULT and str(path) in why

    for changed, part in [
            (kept_runs.fingerprint(replace(CPU, train_steps=2400), "ACT", 1001, [0, 1, 2]), "train.steps"),
            (kept_runs.fingerprint(CPU, "ACT", 1001, [0, 1]), "train.episodes"),
            (kept_runs.fingerprint(replace(CPU, settle_steps=0), "ACT", 1001, [0, 1, 2]), "record.settle_steps"),
            (kept_runs.fingerprint(replace(CPU, eval_episodes=20), "ACT", 1001, [0, 1, 2]), "eval.episodes"),
            ({**expected, "code": {**expected["code"], "lerobot_env_ur5hrc": "0" * 64}}, "code.lerobot_env_ur5hrc"),
            ({**expected, "versions": "other"}, "versions")]:
        result, why = kept_runs.load(tmp_path, "ACT", 1001, changed)
        assert result is None and why.endswith(f"measured with other {part}")
    assert kept_runs.load(tmp_path, "ACT", 1002, expected)[0] is None  # another seed is another run


def test_idagc_runs_depend_on_the_whole_plugin():
    expected = kept_runs.fingerprint(CPU, "BAKU", 1001, [0])
    assert set(expected["code"]) == {"lerobot_env_ur5hrc", "lerobot_policy_idagc"}
    assert set(expected["versions"]) == {"lerobot", "torch", "mujoco", "numpy"}
    # The training seed's runs also write in closed loop: their fingerprint holds those episodes' settings.
    assert "writing" not in expected and kept_runs.fingerprint(CPU, "BAKU", TRAIN_SEED, [0])["writing"] == {
        "seeds": CPU.phri_seeds_per_profile, "profiles": list(CPU.phri_profiles), "max_steps": None}
