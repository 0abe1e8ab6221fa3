"""`idagc-report`: record -> train -> evaluate -> intent and pHRI comparisons -> report/index.md, results.json.

    idagc-report --quick                    # CPU-sized, ~14-17 min on 2 idle cores
    idagc-report --size cpu --ablations     # IDAGC, ACT and the three ablations on 2 cores
    idagc-report --size full --device cuda  # the GPU-sized run, same stages
    idagc-report --size cpu --repeat-seeds 1001  # every method with seeds 1000 and 1001 only
    idagc-report --size cpu --kept-runs docs/results/cpu/runs  # spread over sessions: commit DIR each time

Every stage is a real CLI call (`ur5hrc-record`, `lerobot-train`,
`lerobot-eval`) or an in-process evaluation, logged in OUT/commands.json with
its log file. One episode split (OUT/split.json) serves every stage: the
policies and the intent baselines train on its train episodes only. A stage
whose output exists is not run again, so an interrupted report resumes where it
stopped (`--fresh` starts over).
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import replace
from pathlib import Path
from typing import NamedTuple

import numpy as np
from tqdm.auto import tqdm

from . import kept_runs, plots
from .baselines.oracle import ORACLE_NAME as ORACLE_ROW
from .intent_data import episode_profiles, read_manifest, split_episodes
from .results import build_results, commit, markdown_success_table, write_results
from .runner import Runner, StageFailed
from .sizes import (ABLATIONS, HELD_OUT_LETTER_ROW, METHODS, PAPER_ACTING_FLAGS, PAPER_ACTING_ROW, SIZES, TRAIN_SEED,
                    WRITING, RunSize, seed_row, slug, train_command)
from .train_log import parse_train_log

REPO_ID = "local/ur5hrc_report"
TEST_FRACTION, SPLIT_SEED = 0.2, 0
INTENT_METHOD = "IDAGC"  # the method whose checkpoint the intent and pHRI stages read
INTENT_ROW, HIE_ALONE_ROW = "IDAGC (HIE)", "HIE alone (baselines' training)"
HEADROOM_GOAL = {"slice": "after intent change", "ratio": 0.7, "headroom_closed": 0.5}  # issue 23, item 2
PAPER_HIE_ROW = "IDAGC (HIE), true mode"
PAPER_BASELINES = ["two-layer online (Cremer et al.)", "Bayesian MLP (Ma et al.)", "LSTM (Franceschi et al.)",
                   "constant velocity"]


def stage_record(runner: Runner, size: RunSize, out: Path) -> Path:
    root = out / "data"
    wanted = size.episodes_per_task * len(size.tasks)
    manifest = read_manifest(root)
    if manifest and manifest.get("action_noise", 0.0) != size.action_noise:
        raise StageFailed(f"stage 'record': {root} was recorded with action noise {manifest.get('action_noise', 0.0)} m, "
                          f"this size records {size.action_noise} m: pass --fresh to record it again")
    if manifest and manifest.get("settle_steps", 0) != size.settle_steps:
        raise StageFailed(f"stage 'record': {root} was recorded with {manifest.get('settle_steps', 0)} settle steps, "
                          f"this size records {size.settle_steps}: pass --fresh to record it again")
    have = len(manifest["episodes"]) if manifest else 0
    if have >= wanted:
        return root
    args = ["ur5hrc-record", "--task", *size.tasks, "--episodes", str(wanted - have), "--root", str(root),
            "--repo-id", REPO_ID, "--human-profile", "mixed", "--seed", str(size.record_seed),
            "--image-size", str(size.image_size), "--video" if size.video else "--no-video",
            "--action-noise", str(size.action_noise), "--settle-steps", str(size.settle_steps)]
    if root.exists():
        args.append("--resume")
    runner.run("record", args)
    return root


def stage_split(runner: Runner, size: RunSize, out: Path, root: Path) -> dict:
    """OUT/split.json, recomputed from the dataset each run (cheap) and rewritten only when it changes."""
    path = out / "split.json"
    try:
        split = split_episodes(episode_profiles(root), TEST_FRACTION, SPLIT_SEED, size.held_out_profile)
    except ValueError as err:  # too few episodes to train on: say so like a failed command
        raise StageFailed(f"stage 'split' failed: {err}") from err
    if not path.is_file() or json.loads(path.read_text()) != split:
        path.write_text(json.dumps(split, indent=1) + "\n")
        runner.note("split", f"in-process: split_episodes of {root} ({len(split['train_episodes'])} train, "
                             f"{len(split['test_episodes'])} test, {len(split['held_out_episodes'])} held out) "
                             f"-> {path}", 0.0)
    return split


def _drop_results_of(out: Path, method: str, seed: int) -> None:
    """Remove a run's dir and everything computed from its checkpoint, so none of it outlives a retraining."""
    rows = [method, *((PAPER_ACTING_ROW, HELD_OUT_LETTER_ROW) if method == INTENT_METHOD else ())]
    stale = [out / "train" / slug(seed_row(method, seed)), *(out / "eval" / slug(seed_row(r, seed)) for r in rows)]
    if method == INTENT_METHOD and seed == TRAIN_SEED:  # the curve, Table II and Fig. 5 read this checkpoint
        stale += [*(out / "eval").glob(f"{slug(INTENT_METHOD)}_at_step_*"), out / "intent.json", out / "phri.json"]
    if seed == TRAIN_SEED:  # its WritingAssist episodes
        stale.append(out / "writing" / f"{slug(method)}.json")
    for path in stale:
        if path.is_dir():
            shutil.rmtree(path)
        elif path.exists():
            path.unlink()


def _saved_step(checkpoint: Path, config: dict) -> int:
    """The optimizer step a checkpoint was saved at (lerobot-train's training_state), else its run's length."""
    state = checkpoint.parent / "training_state" / "training_step.json"
    return json.loads(state.read_text())["step"] if state.is_file() else config.get("steps", 0)


def _keep_curve_checkpoints(run_dir: Path, size: RunSize) -> None:
    """Delete the checkpoints saved only so that an interrupted run resumes near where it stopped."""
    curve_steps = {size.train_steps * k // size.curve_checkpoints for k in range(1, size.curve_checkpoints + 1)}
    for step_dir in (run_dir / "checkpoints").glob("[0-9]*"):
        if int(step_dir.name) not in curve_steps:
            shutil.rmtree(step_dir)


def stage_train(runner: Runner, size: RunSize, out: Path, root: Path, method: str, device: str,
                train_episodes: list[int], seed: int = TRAIN_SEED, threads: int | None = None) -> Path:
    """A checkpoint of `size.train_steps` trained on exactly `train_episodes`.

    One from an earlier run is kept only if it was trained so; one that stopped early (a killed report, the
    end of a session) is continued from its last checkpoint with `lerobot-train --resume`.
    """
    row = seed_row(method, seed)
    run_dir = out / "train" / slug(row)
    checkpoint = run_dir / "checkpoints" / "last" / "pretrained_model"
    threads = (threads or size.train_threads) if device == "cpu" else None  # on a GPU the caller's stay
    if (checkpoint / "model.safetensors").is_file():
        config = json.loads((checkpoint / "train_config.json").read_text())
        trained_on = config["dataset"].get("episodes")
        if trained_on == train_episodes and config.get("steps", size.train_steps) == size.train_steps:
            step = _saved_step(checkpoint, config)
            if step < size.train_steps:
                runner.run(f"resume_{slug(row)}_from_{step}", [
                    train_command(method), f"--config_path={checkpoint / 'train_config.json'}", "--resume=true",
                ], threads=threads, log=f"train_{slug(row)}", append=True)
                _keep_curve_checkpoints(run_dir, size)
            return checkpoint
        runner.note(f"drop_{slug(row)}", f"retrain {row}: its checkpoint trained on episodes {trained_on or 'all'} "
                                         f"for {config.get('steps')} steps, not split.json's train episodes for "
                                         f"{size.train_steps}", 0.0)
    _drop_results_of(out, method, seed)  # also a run that saved no checkpoint: lerobot-train wants a new dir
    runner.run(f"train_{slug(row)}", [
        train_command(method), *size.train_flags(method), f"--dataset.repo_id={REPO_ID}", f"--dataset.root={root}",
        f"--dataset.episodes=[{','.join(map(str, train_episodes))}]",
        "--dataset.use_imagenet_stats=false", f"--output_dir={run_dir}", f"--steps={size.train_steps}",
        f"--batch_size={size.batch_size}", "--num_workers=0" if device == "cpu" else "--num_workers=4",
        f"--save_freq={size.save_every}", f"--log_freq={max(1, size.train_steps // 30)}",
        "--policy.push_to_hub=false", f"--policy.device={device}", "--wandb.enable=false", f"--seed={seed}",
    ], threads=threads)
    _keep_curve_checkpoints(run_dir, size)
    return checkpoint


def stage_eval(runner: Runner, size: RunSize, out: Path, checkpoint: Path, method: str, device: str,
               policy_flags: tuple[str, ...] = (), episodes: int | None = None, tasks: tuple[str, ...] | None = None,
               env_flags: tuple[str, ...] = ()) -> dict:
    """{task: {"success": %, "progress": %, "episodes": n, "episode_successes": [0/1 per episode]}} of one
    trained method, from lerobot-eval's eval_info.json.

    progress is the mean over episodes of the share of the task's stages reached: the env's reward is that
    share, so lerobot-eval's avg_max_reward is it. `policy_flags` override the checkpoint's config, `env_flags`
    the env's; `episodes` and `tasks` replace the size's.
    """
    results = {}
    episodes = episodes or size.eval_episodes
    tasks = tasks or size.tasks

    def evaluate(task: str) -> Path:
        eval_dir = out / "eval" / slug(method) / task
        info_path = eval_dir / "eval_info.json"
        if not info_path.is_file():
            if eval_dir.exists():
                shutil.rmtree(eval_dir)
            runner.run(f"eval_{slug(method)}_{task}", [
                "lerobot-eval", f"--policy.path={checkpoint}", "--env.type=ur5_hrc", f"--env.task={task}",
                f"--env.image_size={size.image_size}", f"--eval.n_episodes={episodes}",
                f"--eval.batch_size={min(size.eval_batch_size, episodes)}", "--eval.use_async_envs=false", f"--policy.device={device}",
                f"--seed={size.eval_seed}", f"--output_dir={eval_dir}", *policy_flags, *env_flags,
                *([f"--env.episode_length={size.eval_episode_length}"] if size.eval_episode_length else []),
            ])
        return info_path

    with ThreadPoolExecutor(max_workers=size.parallel_evals) as pool:
        info_paths = list(pool.map(evaluate, tasks))
    for task, info_path in zip(tasks, info_paths, strict=True):
        info = json.loads(info_path.read_text())
        overall = info["overall"]
        results[task] = {"success": overall["pc_success"], "progress": 100.0 * overall["avg_max_reward"],
                         "episodes": overall["n_episodes"],
                         "episode_successes": [int(s) for t in info["per_task"] for s in t["metrics"]["successes"]]}
    return results


def _train_and_evaluate(runner: Runner, size: RunSize, out: Path, root: Path, split: dict, method: str, seed: int,
                        device: str, threads: int | None) -> tuple[Path, dict]:
    """One training run and its rows: {row: stage_eval's results}; IDAGC's also acts as the paper does and
    writes the held-out letter."""
    checkpoint = stage_train(runner, size, out, root, method, device, split["train_episodes"], seed, threads)
    rows = {seed_row(method, seed): stage_eval(runner, size, out, checkpoint, seed_row(method, seed), device)}
    if method == INTENT_METHOD and size.acting_ablations:
        row = seed_row(PAPER_ACTING_ROW, seed)
        rows[row] = stage_eval(runner, size, out, checkpoint, row, device, PAPER_ACTING_FLAGS)
    if method == INTENT_METHOD and size.held_out_letter and WRITING in size.tasks:
        row = seed_row(HELD_OUT_LETTER_ROW, seed)
        rows[row] = stage_eval(runner, size, out, checkpoint, row, device, tasks=(WRITING,),
                               env_flags=(f"--env.letters={size.held_out_letter}",))
    return checkpoint, rows


class Methods(NamedTuple):
    checkpoints: dict  # {row: checkpoint} of the runs trained here
    evaluations: dict  # {row: stage_eval's results}
    writing: dict  # {method: stage_method_writing's result} of TRAIN_SEED's runs
    taken_from: dict  # {row: the kept file it was taken from}


def stage_methods(runner: Runner, size: RunSize, out: Path, root: Path, split: dict, device: str,
                  kept: Path | None = None) -> Methods:
    """Train and evaluate every method with every training seed; TRAIN_SEED's runs also write (WritingAssist).

    On CPU, `size.parallel_runs` runs go side by side, one thread each: two single-threaded trainings on 2
    cores finish sooner than the same two one after the other on two threads. With `kept` (a directory,
    kept_runs), a run is taken from there while its fingerprint matches, and kept there once it has been
    evaluated. IDAGC's TRAIN_SEED run is never kept, since the curve, intent and pHRI stages read its
    checkpoint: it goes last, so a report stopped early has kept as many runs as it could.
    """
    runs = [(method, seed) for method in size.methods for seed in size.train_seeds]
    parallel = size.parallel_runs if device == "cpu" else 1
    threads = 1 if parallel > 1 else None
    taken_from, writing_lock = {}, threading.Lock()

    def run(method: str, seed: int) -> tuple[Path | None, dict]:
        keep = kept is not None and (method, seed) != (INTENT_METHOD, TRAIN_SEED)
        if keep:
            expected = kept_runs.fingerprint(size, method, seed, split["train_episodes"])
            entry, why = kept_runs.load(kept, method, seed, expected)
            runner.note(f"kept_{slug(seed_row(method, seed))}",
                        f"{'taken from' if entry is not None else 'trained:'} {why}", 0.0)
            if entry is not None:
                taken_from.update(dict.fromkeys(entry["rows"], why))
                return None, entry
        checkpoint, rows = _train_and_evaluate(runner, size, out, root, split, method, seed, device, threads)
        result = {"rows": rows}
        if seed == TRAIN_SEED and WRITING in size.tasks:
            with writing_lock:  # in this process: one closed-loop rollout (and its renderers) at a time
                result["writing"] = stage_method_writing(runner, size, out, method, checkpoint, device)
        if keep:
            kept_runs.save(kept, method, seed, expected, result)
        return checkpoint, result

    methods = Methods({}, {}, {}, taken_from)
    with ThreadPoolExecutor(max_workers=parallel) as pool, \
            tqdm(total=len(runs), desc="train + eval", unit="run", leave=False) as bar:
        futures = {r: pool.submit(run, *r) for r in sorted(runs, key=lambda r: r == (INTENT_METHOD, TRAIN_SEED))}
        try:
            for future in as_completed(futures.values()):
                future.result()
                bar.update()
        except BaseException:
            pool.shutdown(wait=True, cancel_futures=True)  # the runs under way end; none starts after a failure
            raise
    for method, seed in runs:  # the table's order: each method's seeds together
        checkpoint, result = futures[method, seed].result()
        if checkpoint is not None:
            methods.checkpoints[seed_row(method, seed)] = checkpoint
        methods.evaluations.update(result["rows"])
        if "writing" in result:
            methods.writing[method] = result["writing"]
    return methods


def stage_curve(runner: Runner, size: RunSize, out: Path, checkpoint: Path, device: str) -> list[dict]:
    """Success of IDAGC's intermediate checkpoints (lerobot-train saves curve_checkpoints of them), with
    curve_episodes per task, and of the last one: where underfitting shows, success still climbs."""
    points = []
    for step_dir in sorted(checkpoint.parent.parent.glob("[0-9]*")):
        step = int(step_dir.name)
        if step_dir.resolve() == checkpoint.parent.resolve():
            continue  # the last checkpoint: its full evaluation is the success table's
        row = f"{INTENT_METHOD} at step {step}"
        results = stage_eval(runner, size, out, step_dir / "pretrained_model", row, device,
                             episodes=size.curve_episodes)
        points += [{"step": step, "task": t, "success": r["success"], "episodes": r["episodes"]}
                   for t, r in results.items()]
    return points


def stage_intent(runner: Runner, size: RunSize, out: Path, root: Path, split: dict, checkpoint: Path,
                 device: str) -> dict:
    """Table II on split.json: every predictor trains on its train episodes and is scored on the test episodes
    and, as their own slice, the held-out profile's episodes."""
    result_path = out / "intent.json"
    if result_path.is_file():
        cached = json.loads(result_path.read_text())
        if cached.get("split") == split and {"paper", "change", "oracle", "epochs_run"} <= set(cached) and (
                cached["oracle"]["skipped"] or any(r["method"] == ORACLE_ROW for r in cached["paper"]["rows"])):
            return cached  # older files lack some of these
    from .baselines import ALL_BASELINES
    from .baselines.oracle import PlanOracle, skip_reason
    from .hie import HIEPredictor
    from .hie_alone import HIEAlone
    from .intent_data import load_intent_set
    from .intent_eval import evaluate, predict

    start = time.time()
    data = load_intent_set(root)
    train, test = data.of_episodes(split["train_episodes"]), data.of_episodes(split["test_episodes"])
    held_out = data.of_episodes(split["held_out_episodes"])
    predictors = {INTENT_ROW: HIEPredictor(checkpoint, REPO_ID, root, device),
                  HIE_ALONE_ROW: HIEAlone(epochs=size.intent_epochs, batch_size=64)}
    for name, cls in ALL_BASELINES.items():
        predictors[name] = cls() if name == "constant_velocity" else cls(epochs=size.intent_epochs)
    skipped = skip_reason(data)  # a dataset recorded before the plan column: no bound, said in the report
    if not skipped:
        predictors[ORACLE_ROW] = PlanOracle()
    scored = data.of_episodes(split["test_episodes"] + split["held_out_episodes"])
    rows = evaluate(predictors, train, scored, split["held_out_profile"])
    example = _intent_example(test, predictors, predict)
    change = _intent_change(test, predictors, predict)
    paper = _paper_protocol(size, checkpoint, root, device, train, test)
    runner.note("intent", f"in-process: Table II on {root}, episodes of {out / 'split.json'}", time.time() - start)
    result = {"rows": rows, "train_frames": len(train), "test_frames": len(test), "held_out_frames": len(held_out),
              "example": example, "split": split, "paper": paper, "change": change,
              "oracle": {"method": ORACLE_ROW, "skipped": skipped,
                         "kept": None if skipped else predictors[ORACLE_ROW].describe()},
              "epochs_run": {name: p.epochs_run for name, p in predictors.items() if getattr(p, "epochs_run", 0)}}
    result_path.write_text(json.dumps(result, indent=1) + "\n")
    return result


def _intent_change(test, predictors: dict, predict) -> dict:
    """{method: {"curve": error per 0.1 s since an intent change, "recovery_s"}} on the test frames."""
    from .intent_change import error_after_change, frame_errors, recovery_time_s

    out = {}
    for name, predictor in predictors.items():
        curve = error_after_change(frame_errors(predict(predictor, test)[0], test.Y, test.mask), test.since_change_s)
        out[name] = {"curve": curve, "recovery_s": recovery_time_s(curve)}
    return out


KINEMATIC_ROW = "constant_velocity"  # the one predictor that never reads the force (the learned ones get X's f_h)


def _change_rows(change: dict) -> list[dict]:
    """Per method: its recovery, how many ms before constant velocity's (at the frames' 100 ms resolution),
    and its error curve."""
    kinematic = change.get(KINEMATIC_ROW, {}).get("recovery_s", float("nan"))
    rows = []
    for name, entry in change.items():
        at = {r["t_s"]: r["error_mm"] for r in entry["curve"]}
        rows.append({"method": name, "recovery_s": entry["recovery_s"],
                     "lead_ms": round(1000 * (kinematic - entry["recovery_s"]), 1),
                     **{f"{t:.1f} s": at.get(t, float("nan")) for t in (0.0, 0.2, 0.4, 0.6, 0.8)}})
    return rows


def _paper_protocol(size: RunSize, checkpoint: Path, root: Path, device: str, train, test) -> dict:
    """Table II as the paper measures it (paper_protocol.py): PHRIObstacle's physical frames, 10 ms and 0.1 s."""
    from .baselines import BayesianMLPBaseline, ConstantVelocityBaseline, LSTMBaseline
    from .baselines.online_mlp import OnlineMLPBaseline
    from .baselines.oracle import PlanOracle, skip_reason
    from .hie import HIEPredictor
    from .hie_alone import HIEAlone
    from .paper_protocol import SHORT_HORIZON, paper_rows, physical_frames

    train, test = physical_frames(train), physical_frames(test)
    if not len(train) or not len(test):
        return {"rows": [], "train_frames": len(train), "test_frames": len(test)}
    horizon, epochs = SHORT_HORIZON, size.intent_epochs
    predictors = {
        PAPER_HIE_ROW: HIEPredictor(checkpoint, REPO_ID, root, device, gate_with_label=True),
        f"{INTENT_ROW}, its mode head's gating": HIEPredictor(checkpoint, REPO_ID, root, device),
        "HIE alone": HIEAlone(horizon=horizon, epochs=epochs, batch_size=64),
        "two-layer online (Cremer et al.)": OnlineMLPBaseline(horizon=horizon, hidden=64, epochs=epochs),
        "Bayesian MLP (Ma et al.)": BayesianMLPBaseline(horizon=horizon, epochs=epochs),
        "LSTM (Franceschi et al.)": LSTMBaseline(horizon=horizon, epochs=epochs),
        "constant velocity": ConstantVelocityBaseline(horizon=horizon),
    }
    if not skip_reason(train):
        predictors[ORACLE_ROW] = PlanOracle()
    return {"rows": paper_rows(predictors, train, test), "train_frames": len(train), "test_frames": len(test)}


def stage_phri(runner: Runner, size: RunSize, out: Path, checkpoint: Path, device: str) -> dict:
    """Fig. 5: IDAGC vs full-time admittance vs role switching in closed loop on PHRIObstacle, held-out seeds."""
    result_path = out / "phri.json"
    if not result_path.is_file():
        from .phri_eval import run_phri_comparison

        start = time.time()
        seeds = range(size.eval_seed, size.eval_seed + size.phri_seeds_per_profile)
        result = run_phri_comparison(checkpoint, seeds, list(size.phri_profiles), device, with_expert=True,
                                     max_steps=size.eval_episode_length,
                                     acting_variants=size.acting_ablations)
        runner.note("phri", f"in-process: run_phri_comparison({checkpoint}, seeds {seeds.start}..{seeds.stop - 1}, "
                            f"profiles {', '.join(size.phri_profiles)})", time.time() - start)
        result_path.write_text(json.dumps(result) + "\n")
    return json.loads(result_path.read_text())


def _writing_wanted(size: RunSize, checkpoints: dict) -> dict:
    """What a writing result was computed with: a cached one is used only if it equals this."""
    seeds = list(range(size.eval_seed, size.eval_seed + size.phri_seeds_per_profile))
    return {"checkpoints": {row: str(path) for row, path in checkpoints.items()}, "seeds": seeds,
            "profiles": list(size.phri_profiles), "held_out_letter": size.held_out_letter if checkpoints else None,
            "max_steps": size.eval_episode_length}


def _run_writing(runner: Runner, size: RunSize, path: Path, checkpoints: dict, device: str) -> dict:
    """run_writing_comparison of `checkpoints` ({row: checkpoint}; none: the controllers and the expert),
    cached in `path`."""
    wanted = _writing_wanted(size, checkpoints)
    if path.is_file():
        cached = json.loads(path.read_text())
        if {k: cached.get(k) for k in wanted} == wanted:
            return cached
    from .writing_eval import run_writing_comparison

    start = time.time()
    names = ", ".join(checkpoints) or "the pHRI controllers and the expert"
    seeds = wanted["seeds"]
    result = run_writing_comparison(checkpoints, seeds, size.phri_profiles, device, max_steps=size.eval_episode_length,
                                    held_out_letter=wanted["held_out_letter"], held_out_methods=(INTENT_METHOD,),
                                    references=not checkpoints)
    runner.note(f"writing_{slug(next(iter(checkpoints), 'references'))}",
                f"in-process: run_writing_comparison({names}, seeds {seeds[0]}..{seeds[-1]}, profiles "
                f"{', '.join(size.phri_profiles)})", time.time() - start)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(result) + "\n")
    return result


def stage_method_writing(runner: Runner, size: RunSize, out: Path, method: str, checkpoint: Path,
                         device: str) -> dict:
    """One method's TRAIN_SEED checkpoint in closed loop on WritingAssist (IDAGC also on the held-out letter).
    It runs with the method's training, so that a kept run keeps it and needs no checkpoint later."""
    return _run_writing(runner, size, out / "writing" / f"{slug(method)}.json", {method: checkpoint}, device)


def stage_writing(runner: Runner, size: RunSize, out: Path, per_method: dict, device: str) -> dict:
    """Figs. 7-8: each method's episodes (`per_method`, {method: stage_method_writing's result}) beside the pHRI
    controllers' and the expert's on the same held-out seeds and profiles, written to OUT/writing.json.
    {"skipped": why} without the task."""
    if WRITING not in size.tasks:
        return {"skipped": f"{WRITING} is not among the tasks of the {size.name} size ({', '.join(size.tasks)})."}
    parts = [*per_method.values(), _run_writing(runner, size, out / "writing" / "references.json", {}, device)]
    result = {**parts[-1], "checkpoints": {k: v for r in parts for k, v in r["checkpoints"].items()},
              "held_out_letter": size.held_out_letter, "rows": [row for r in parts for row in r["rows"]],
              "episodes": [e for r in parts for e in r["episodes"]]}
    (out / "writing.json").write_text(json.dumps(result) + "\n")
    return result


def _writing_section(writing: dict) -> str:
    """The report's Figs. 7-8 subsection, or why it was skipped."""
    if "skipped" in writing:
        return f"Skipped: {writing['skipped']}"
    from .phri_eval import DEFINITIONS, PHASE_WINDOW, markdown_table
    from .writing_eval import CONTROLLER_NOTE, LATENCY_NOTE, SCORES_NOTE, TABLE_COLUMNS

    seeds, letter = writing["seeds"], writing["held_out_letter"]
    idagc = next((r for r in writing["rows"] if r["method"] == INTENT_METHOD and r["profile"] == "all"), None)
    if idagc is None:
        measured = ""
    elif idagc["theta_deg"] is None:  # theta defined means the human pushed, so I_ASST and mu are too
        measured = " This run's IDAGC never reached the writing phase."
    else:
        measured = (f" This run's IDAGC: theta {idagc['theta_deg']:.1f} deg, I_ASST {idagc['i_asst_n']:.2f} N, "
                    f"mu {100 * idagc['mu']:.1f} %.")
    return f"""Closed loop on WritingAssist-v0, seeds {seeds[0]}..{seeds[-1]} per profile (never recorded): the robot
fetches the marker (autonomous), brings it to the human's hand (remote cooperation), writes a capital with the
human (physical interaction) and puts the marker back when asked (autonomous). Each method's seed-{TRAIN_SEED}
checkpoint{f'; "{HELD_OUT_LETTER_ROW}" writes only {letter}, the letter no recording holds' if letter else ''}.
Window: {PHASE_WINDOW}; here from the handover to the human's release, the ticks the task scores its writing on.
{DEFINITIONS}
{SCORES_NOTE}
{CONTROLLER_NOTE}
{LATENCY_NOTE}
Goals: IDAGC writing-phase theta < 60 deg, mu > 0.8 (the paper reports theta 78.5 deg, I_ASST 1.34 N,
mu 64.7 %).{measured}

{markdown_table([r for r in writing["rows"] if r["profile"] == "all"], TABLE_COLUMNS)}

Per profile:

{markdown_table([r for r in writing["rows"] if r["profile"] != "all"], TABLE_COLUMNS)}"""


def _intent_example(test, predictors: dict, predict) -> dict:
    """The first test frame right after an intent change (else the first physical one), for Fig. 4d."""
    candidates = np.flatnonzero(test.after_change) if test.after_change.any() else np.flatnonzero(test.mode == 2)
    i = int(candidates[0]) if len(candidates) else 0
    one = test.subset(np.array([i]))
    return {
        "row": int(test.index[i]), "episode": int(test.episode[i]),
        "history": test.X[i, :, :3].tolist(), "true": test.Y[i, :, :3].tolist(),
        "predictions": {name: predict(p, one)[0][0, :, :3].tolist() for name, p in predictors.items()},
    }


def _fmt(v) -> str:
    return f"{v:.2f}" if isinstance(v, float) else str(v)


def _table(rows: list[dict], columns: list[str]) -> str:
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(_fmt(r.get(c, "")) for c in columns) + " |" for r in rows]
    return "\n".join(lines)


def _held_out_section(intent: dict, columns: list[str]) -> str:
    """Table II rows of the profile held out of training, or why there are none."""
    from .intent_eval import held_out_slice

    split = intent["split"]
    profile, episodes = split["held_out_profile"], split["held_out_episodes"]
    if not profile:
        return "No human profile was held out of training in this run."
    if not episodes:
        return f"Skipped: the dataset has no episode of the held-out profile {profile} (too few episodes recorded)."
    rows = [r for r in intent["rows"] if r["slice"] == held_out_slice(profile)]
    return (f"No policy or baseline trained on the {profile} human profile (episodes {episodes}, "
            f"{intent['held_out_frames']} frames), so this slice measures generalisation to an unseen human.\n\n"
            + _table(rows, columns))


_ACTING_ROWS = """ The "IDAGC without ..." rows are the same checkpoint with one switch off, "paper acting" with all
three off."""


def write_report(report_dir: Path, out: Path, size: RunSize, root: Path, evaluations: dict, intent: dict,
                 phri: dict, curve: list[dict], writing: dict, taken_from: dict | None = None) -> Path:
    """`taken_from`: {row: the kept file (kept_runs) it was taken from} for rows not trained by this run."""
    from lerobot_env_ur5hrc.tasks import TASKS as TASK_RULES

    from .intent_eval import held_out_slice, ratio_to_best_baseline
    from .phri_eval import DEFINITIONS, PHASE_WINDOW, markdown_table, plot_phri

    report_dir.mkdir(parents=True, exist_ok=True)
    manifest = read_manifest(root) or {"episodes": []}
    train_log = out / "logs" / "train_idagc.log"
    train_rows = parse_train_log(train_log) if train_log.is_file() else []
    if train_rows:
        plots.loss_curve(train_rows, report_dir / "train_loss.png")
    plots.success_curve(curve, report_dir / "success_curve.png")
    intent = {**intent, "headroom": _headroom(intent)}  # computed from the rows, so never stale in a cache
    results = build_results(size, evaluations, intent, phri, TRAIN_SEED, curve, writing=writing,
                            taken_from=taken_from)
    success, progress = ({m: {t: r[key] for t, r in per_task.items()} for m, per_task in evaluations.items()}
                         for key in ("success", "progress"))
    stage_rows = [{"task": t.removesuffix("-v0"), "stages": " → ".join(TASK_RULES[t.removesuffix("-v0")].stages)}
                  for t in size.tasks]
    plots.success_bars(success, report_dir / "success.png")
    ex = intent["example"]
    plots.intent_around_change(
        np.array(ex["true"]), {k: np.array(v) for k, v in ex["predictions"].items()}, np.array(ex["history"]),
        report_dir / "intent_example.png", f"test episode {ex['episode']}, dataset row {ex['row']}")

    plot_phri(phri["traces"], report_dir / "phri.png")
    plots.error_after_change(intent["change"], report_dir / "intent_change.png")
    episodes = manifest["episodes"]
    per_task = {}
    for e in episodes:
        per_task.setdefault(e["task"], []).append(e)
    dataset_rows = [{"task": t, "episodes": len(es), "frames": sum(e["frames"] for e in es),
                     "profiles": ", ".join(sorted({e["human_profile"] for e in es}))} for t, es in per_task.items()]
    metric_cols = ["method", "slice", "frames", "e_avg_mm", "e_max_mm", "ade_0.1s_mm", "fde_0.1s_mm", "ade_0.5s_mm",
                   "fde_0.5s_mm", "ade_1s_mm", "fde_1s_mm", "min_ade_1s_mm"]
    main_slices = [r for r in intent["rows"] if r["slice"] in ("all", "after intent change")]
    profile_rows = [r for r in intent["rows"] if r["slice"].startswith("profile")]
    split = intent["split"]
    held_out = held_out_slice(split["held_out_profile"]) if split["held_out_profile"] else None
    in_distribution = [r for r in intent["rows"] if r["slice"] != held_out]
    baselines = _baselines(intent["rows"])
    ratios = {name: ratio_to_best_baseline(in_distribution, name, baselines=baselines)
              for name in (INTENT_ROW, HIE_ALONE_ROW)}
    commands = json.loads((out / "commands.json").read_text()) if (out / "commands.json").is_file() else []
    last_loss = train_rows[-1] if train_rows else {}

    text = f"""# IDAGC report ({size.name} run)

Written by `idagc-report --size {size.name}` on {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())};
methods: {", ".join(size.methods)}.
Outputs and logs: `{out}`. Every number below comes from the commands listed at the end.

## Dataset

`ur5hrc-record`, mixed human profiles, seeds from {size.record_seed}, {size.image_size} px cameras,
DART action noise {size.action_noise} m (the expert's executed set-points are perturbed, its own actions recorded),
{size.settle_steps} expert steps recorded after each success.

{_table(dataset_rows, ["task", "episodes", "frames", "profiles"])}

Episodes split whole (`{out / "split.json"}`, seed {split["seed"]}): {len(split["train_episodes"])} train,
{len(split["test_episodes"])} test, {len(split["held_out_episodes"])} of the held-out profile
({split["held_out_profile"] or "none"}). Every policy and intent baseline trains on the train episodes only.

## Training

`lerobot-train --policy.type=idagc --dataset.episodes=<train episodes>`, {size.train_steps} steps,
batch {size.batch_size}.
Last logged: {", ".join(f"{k} {v:.4g}" for k, v in last_loss.items() if k != "step")} at step {last_loss.get("step", "-")}.

![losses](train_loss.png)

Success while training (`lerobot-eval` of the intermediate checkpoints, {size.curve_episodes} episodes per task;
the last point is the full evaluation below): a curve still climbing at the end means the run underfits.

![success while training](success_curve.png)

## Task success (`lerobot-eval`, {size.eval_episodes} episodes per task, seeds from {size.eval_seed}, in %)

Every method trained with the same data, steps and batch size. "{PAPER_ACTING_ROW}" is IDAGC's checkpoint
acting in physical interaction as the paper does, on the temporal ensemble of the action head's set-points
(`{" ".join(PAPER_ACTING_FLAGS)}`). The ablations, where run (`--ablations`), train IDAGC with one part removed:
{"; ".join(f'"{m}" `{" ".join(METHODS[m][1:])}`' for m in ABLATIONS)}.

{_table([{"method": m, **{t.removesuffix("-v0"): v for t, v in s.items()}} for m, s in success.items()],
         ["method", *(t.removesuffix("-v0") for t in size.tasks)])}

Mean over IDAGC's training seeds with a 95 % interval (bootstrap over seeds, then episodes within each seed),
each seed's value in brackets. Two rows differ where their intervals do not overlap.
{_kept_section(taken_from)}
{markdown_success_table(results)}
![success](success.png)

Progress: the share of a task's stages an episode reached, mean over the episodes, in % (the env's reward is
that share; lerobot-eval's `avg_max_reward`). It shows how far a policy gets where it does not succeed.

{_table([{"method": m, **{t.removesuffix("-v0"): v for t, v in p.items()}} for m, p in progress.items()],
         ["method", *(t.removesuffix("-v0") for t in size.tasks)])}

{_table(stage_rows, ["task", "stages"])}

## Intent estimation (the paper's Table II)

Frames of the test episodes ({intent["test_frames"]} test, {intent["train_frames"]} train frames; the held-out
profile's episodes are apart, below).
Errors in mm: e_avg / e_max over every valid future step (100 Hz, 1 s horizon); ADE/FDE at 0.1, 0.5, 1.0 s;
minADE over 20 samples where the method samples. "after intent change": frames within 1 s after the scripted
human changed intent.

{_table(main_slices, metric_cols)}

{_headroom_section(intent)}

e_avg over 1 s / the best baseline's, per slice (the goal is on the headroom table above):
{chr(10).join(f"- {name}: " + ", ".join(f"{k} {v:.2f}" for k, v in sorted(r.items())) for name, r in ratios.items() if r)}

### As the paper measures it

PHRIObstacle's physical-interaction frames of the same split ({intent["paper"]["train_frames"]} train,
{intent["paper"]["test_frames"]} test), 100 Hz, horizons of one sample and of 0.1 s, position error in mm;
the baselines are trained for 0.1 s, every method is gated by the true mode, and "{INTENT_ROW}, its mode
head's gating" acts as the policy does.

{_table(intent["paper"]["rows"], ["method", "horizon", "frames", "e_avg_mm", "e_max_mm"])}

e_avg / best baseline's (goal <= 0.33; the paper: 0.13): {_paper_ratio(intent)}; the privileged oracle's (the
human's own plan): {_paper_ratio(intent, ORACLE_ROW)}

### At an intent change

Mean position error over the next 0.5 s (mm) against the time since the scripted human changed intent,
per 0.1 s; recovery_s: when the error has fallen halfway from its peak to its value 0.9 s after the change;
lead_ms: how much sooner than constant velocity, the one purely kinematic predictor (the learned baselines
also read f_h), at the frames' 100 ms resolution.
The HIE reads the human's force, which leads the motion: it should recover before the kinematic baseline.

{_table(_change_rows(intent["change"]), ["method", "recovery_s", "lead_ms", "0.0 s", "0.2 s", "0.4 s", "0.6 s", "0.8 s"])}

![error after an intent change](intent_change.png)

"{HIE_ALONE_ROW}" is the policy's HIE architecture trained on its own, with the baselines' inputs and loop
(batch 64): it separates the architecture from the joint training budget of the policy. Every learned
predictor trains until its validation loss (the last tenth of the train rows) has not improved for 5 epochs,
at most {size.intent_epochs}, and keeps its best epoch; epochs run:
{", ".join(f"{name} {n}" for name, n in intent["epochs_run"].items()) or "-"}.

Per human profile:

{_table(profile_rows, ["method", "slice", "frames", "e_avg_mm", "e_max_mm", "ade_1s_mm", "fde_1s_mm"])}

Held-out human profile:

{_held_out_section(intent, metric_cols)}

![intent example](intent_example.png)

## Physical interaction quality (the paper's Fig. 5)

Closed loop on PHRIObstacle-v0, seeds {phri["seeds"][0]}..{phri["seeds"][-1]} per profile (never recorded).
Window: {PHASE_WINDOW} (the paper scores full-time admittance over its whole run).
{DEFINITIONS}
"expert (privileged)" reads the human's hidden intent and is a reference.
IDAGC acts in physical interaction with three inference-only switches: x, y, z set-points from the HIE's
predicted hand trajectory (`--policy.acting.intent_setpoint_lookahead_s`), moved by the human's push over a stiffness
(`--policy.acting.compliance_stiffness`), and the newest chunk instead of the temporal ensemble
(`--policy.acting.newest_chunk_in_physical`); the defaults were chosen on seeds from 200000, which this table never
uses.{_ACTING_ROWS if size.acting_ablations else ""}
Goals: IDAGC theta < 60 deg, mu > 0.8, W+ <= 0.5x full-time admittance's.

{markdown_table([r for r in phri["rows"] if r["profile"] == "all"])}

Per profile:

{markdown_table([r for r in phri["rows"] if r["profile"] != "all"])}

![pHRI](phri.png)

### Writing task (the paper's Figs. 7-8)

{_writing_section(writing)}

## Commands

{_table(commands, ["stage", "seconds", "exit_code", "command"])}
"""
    path = report_dir / "index.md"
    path.write_text(text)
    write_results(report_dir / "results.json", results)
    return path


def _kept_section(taken_from: dict | None) -> str:
    if not taken_from:
        return ""
    lines = "\n".join(f"- {row}: {why}" for row, why in taken_from.items())
    return (f"\nRows not trained by this run: taken from runs kept earlier with the same code, data and flags "
            f"(`--kept-runs`):\n{lines}\n")


def _baselines(rows: list[dict]) -> list[str]:
    """The methods of the intent rows that are baselines: not the HIE rows, not the privileged oracle."""
    return sorted({r["method"] for r in rows} - {INTENT_ROW, HIE_ALONE_ROW, ORACLE_ROW})


def _headroom(intent: dict) -> dict:
    """headroom.headroom_table of the two HIE rows: ratio to the best baseline, share of the headroom to the oracle."""
    from .headroom import headroom_table

    oracle = intent.get("oracle") or {"skipped": "this intent.json was computed before the oracle existed"}
    return headroom_table(intent["rows"], [INTENT_ROW, HIE_ALONE_ROW], _baselines(intent["rows"]),
                          None if oracle["skipped"] else ORACLE_ROW, no_oracle=f"oracle skipped: {oracle['skipped']}")


def _headroom_section(intent: dict) -> str:
    """The bound under the long-horizon table: the oracle, each HIE row's ratio and headroom closed, the goal."""
    from .headroom import HEADROOM_METRIC

    oracle = intent.get("oracle") or {}
    if oracle.get("skipped"):
        head = f"Oracle skipped: {oracle['skipped']}."
    else:
        head = (f'Bound: "{ORACLE_ROW}" knows the scripted human\'s hidden plan (recorded per frame; simulator '
                f"only, not a baseline), trained on the train episodes only; per mode it kept: {oracle.get('kept')}.")
    rows, columns = [], ["method"]
    for method, per_slice in intent["headroom"].items():  # one row per method, so a slice is a column pair
        row, notes = {"method": method}, []
        for slice_, e in per_slice.items():
            row[f"ratio, {slice_}"] = "-" if e["ratio"] is None else e["ratio"]
            row[f"headroom closed, {slice_}"] = "-" if e["headroom_closed"] is None else e["headroom_closed"]
            notes += [e["why"]] if e["why"] else []  # each names its slice, or holds for every slice
        rows.append({**row, "note": "; ".join(dict.fromkeys(notes))})
        columns += [c for c in row if c not in columns]
    goal = HEADROOM_GOAL
    verdicts = []
    for method, per_slice in intent["headroom"].items():
        e = per_slice.get(goal["slice"], {})
        if e.get("ratio") is None or e.get("headroom_closed") is None:
            verdicts.append(f"{method} not checked ({e.get('why') or 'no ratio'})")
        else:
            met = e["ratio"] <= goal["ratio"] and e["headroom_closed"] >= goal["headroom_closed"]
            verdicts.append(f"{method} {'met' if met else 'NOT met'} "
                            f"({e['ratio']:.2f}x, {e['headroom_closed']:.2f} closed)")
    return f"""{head}
Ratio: the method's ADE over 1 s (`{HEADROOM_METRIC}`) / the best baseline's;
headroom closed: (best baseline - method) / (best baseline - oracle), 0 at the best baseline, 1 at the oracle.

{_table(rows, [*columns, "note"])}

Goal ({goal["slice"]}: ratio <= {goal["ratio"]} and headroom closed >= {goal["headroom_closed"]}): \
{"; ".join(verdicts)}."""


def _paper_ratio(intent: dict, method: str = PAPER_HIE_ROW) -> str:
    from .intent_eval import ratio_to_best_baseline

    ratios = ratio_to_best_baseline(intent["paper"]["rows"], method, baselines=PAPER_BASELINES,
                                    group_key="horizon")
    return ", ".join(f"{h} {r:.2f}" for h, r in ratios.items()) or "-"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="idagc-report", description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", choices=sorted(SIZES), default="full", help="run size (default: full)")
    parser.add_argument("--quick", action="store_const", const="quick", dest="size", help="same as --size quick")
    parser.add_argument("--out", type=Path, default=None, help="work directory (default: outputs/report-<size>)")
    parser.add_argument("--report-dir", type=Path, default=Path("report"), help="where index.md and PNGs go")
    parser.add_argument("--device", default="cpu", help="torch device for training and evaluation")
    parser.add_argument("--ablations", action="store_true",
                        help="also train and evaluate BAKU and IDAGC without HIE, force or FiLM (--size full always does)")
    parser.add_argument("--repeat-seeds", type=_seed_list, default=None, metavar="N,N",
                        help=f"also train every method with these lerobot-train seeds (the first run's is "
                             f"{TRAIN_SEED}), each its own row, and report the spread over seeds")
    parser.add_argument("--kept-runs", type=Path, default=None, metavar="DIR",
                        help="keep each finished run in DIR (small JSON files; commit them) and take it from "
                             "there, instead of training again, while its code, data and flags are unchanged: a "
                             "report larger than one session spreads over several (IDAGC's seed-1000 run, whose "
                             "checkpoint the later stages read, always trains)")
    parser.add_argument("--fresh", action="store_true", help="delete the work directory first")
    return parser


def _seed_list(text: str) -> tuple[int, ...]:
    try:
        return tuple(int(s) for s in text.split(",") if s.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integer seeds, got {text!r}") from None


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    size = SIZES[args.size].with_ablations() if args.ablations else SIZES[args.size]
    if args.repeat_seeds is not None:
        try:
            size = replace(size, repeat_seeds=args.repeat_seeds)
        except ValueError as err:
            parser.error(str(err))
    commit()  # the code that runs now, named in results.json however long the run takes
    out = args.out or Path("outputs") / f"report-{size.name}"
    if args.fresh and out.exists():
        shutil.rmtree(out)
    runner = Runner(out)
    with tqdm(total=8, desc="idagc-report", unit="stage") as bar:

        def stage(name, fn, *fn_args):
            bar.set_postfix_str(name)
            result = fn(*fn_args)
            bar.update()
            return result

        try:
            root = stage("record", stage_record, runner, size, out)
            split = stage("split", stage_split, runner, size, out, root)
            methods = stage("train + eval", stage_methods, runner, size, out, root, split, args.device,
                            args.kept_runs)
            evaluations, checkpoint = methods.evaluations, methods.checkpoints[INTENT_METHOD]
            curve = stage("curve", stage_curve, runner, size, out, checkpoint, args.device)
            curve += [{"step": size.train_steps, "task": t, "success": r["success"], "episodes": r["episodes"]}
                      for t, r in evaluations[INTENT_METHOD].items()]
            if args.device == "cpu" and size.train_threads:  # the in-process stages run alone on the cores
                import torch

                torch.set_num_threads(size.train_threads)
            intent = stage("intent", stage_intent, runner, size, out, root, split, checkpoint, args.device)
            phri = stage("pHRI", stage_phri, runner, size, out, checkpoint, args.device)
            writing = stage("writing", stage_writing, runner, size, out, methods.writing, args.device)
            path = stage("write", write_report, args.report_dir, out, size, root, evaluations, intent, phri, curve,
                         writing, methods.taken_from)
        except StageFailed as err:
            print(f"idagc-report: {err}", file=sys.stderr)
            return 1
    print(f"report written to {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
