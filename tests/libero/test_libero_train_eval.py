"""End to end on LIBERO, tiny: scripted demonstrations recorded into a LeRobotDataset, `lerobot-train
--policy.type=idagc` (force and HIE off, as the paper ran LIBERO) for two steps, and LeRobot's own
`lerobot-eval --env.type=libero` running that checkpoint: the Table I analog's stages at size `tiny`; then
the same table on an empty folder from the kept evaluation alone."""

import json


def test_scripted_demos_train_idagc_and_lerobot_eval_runs_it(tmp_path, run_in_libero_venv):
    screen = tmp_path / "screen.json"  # the one task the check below records (10 of 10 in the real screen)
    screen.write_text(json.dumps({"episodes": 1, "results": [{"task": "libero_90:46", "episodes": 1, "successes": 1}]}))
    out, kept = tmp_path / "table1", tmp_path / "kept"

    def table1(out_dir):
        proc = run_in_libero_venv(["-m", "idagc_bench.libero", "table1", "--screen", str(screen), "--out", str(out_dir),
                                   "--size", "tiny", "--episode-length", "5", "--kept-runs", str(kept)], timeout=900)
        assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
        return proc.stdout

    table1(out)

    meta = json.loads((out / "data" / "libero_90" / "meta" / "info.json").read_text())
    inputs = {"observation.images.image", "observation.images.image2", "observation.state"}
    assert inputs | {"action"} <= set(meta["features"])
    assert meta["fps"] == 20 and meta["total_episodes"] == 1
    row = "idagc_no_force_no_hie_baku_seed_1000"
    config = json.loads((out / "train" / "libero_90" / row / "checkpoints" / "last" / "pretrained_model" /
                         "config.json").read_text())
    assert config["type"] == "idagc" and not config["use_force"] and not config["use_intent"]
    assert set(config["input_features"]) == inputs
    info = json.loads((out / "eval" / "libero_90" / row / "eval_info.json").read_text())
    assert info["overall"]["n_episodes"] == 1 and info["per_task"][0]["task_id"] == 46
    table = json.loads((out / "table1.json").read_text())["table"]
    assert "libero_90" in table["IDAGC (no force, no HIE) = BAKU"]

    again = tmp_path / "again"  # another session's empty folder: nothing recorded or trained, the number kept
    said = table1(again)
    assert "[skipped] record libero_90" in said and "[kept] eval" in said, said
    assert not (again / "data").exists() and not (again / "train").exists()
    assert json.loads((again / "table1.json").read_text())["table"] == table
