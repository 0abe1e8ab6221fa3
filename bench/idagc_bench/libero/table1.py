"""The paper's Table I (LIBERO-90 91.1 %, LIBERO-10 91.0 % for IDAGC; BAKU 90 / 86 %) as an analog on the
LIBERO tasks the scripted controller solves: per suite one multi-task dataset of scripted demonstrations,
each method trained per seed with `lerobot-train`, evaluated with LeRobot's own `lerobot-eval
--env.type=libero` on the init states the recording left out (0 .. eval_episodes-1).

What the analog can and cannot show: LIBERO has no force, no human and no intent labels, and LeRobot's libero
env gives a policy only the two cameras and the 8-D state, so IDAGC without force and without the HIE (what
the paper ran, "we disable the force encoder") is, in this plugin, the bench's BAKU row (`sizes.METHODS`):
the two rows of Table I are one configuration here. The table therefore reports that row, IDAGC without FiLM
(what the language conditioning adds) and LeRobot's ACT (no language; the MT-ACT stand-in).

    python -m idagc_bench.libero table1 --screen screen_90.json screen_10.json --out runs/libero_table1 --plan
    python -m idagc_bench.libero table1 --screen screen_90.json screen_10.json --out runs/libero_table1 --size cpu --jobs 2 \
        --kept-runs docs/results/libero/runs
"""

from __future__ import annotations

import json
import shutil
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from .. import kept_runs, sizes
from ..results import bootstrap_interval
from ..runner import Runner
from ..sizes import METHODS, policy_flags, slug

# The flags a LIBERO dataset needs on top of BAKU's (which has no goal head, that needs the anchors): its
# actions are OSC deltas, not EE poses (no state anchors), and it runs at 20 Hz.
LIBERO_IDAGC_FLAGS = policy_flags({"extras.action_anchor_state_indices": "[]", "extras.action_offset_scales": "[]",
                                   "acting.control_rate_hz": 20})
ROWS = {
    "IDAGC (no force, no HIE) = BAKU": METHODS["BAKU"] + LIBERO_IDAGC_FLAGS,
    "IDAGC without FiLM": METHODS["BAKU"] + LIBERO_IDAGC_FLAGS + ["--policy.use_film=false"],
    "ACT": METHODS["ACT"],
}
PAPER = {"IDAGC (no force, no HIE) = BAKU": {"libero_90": (91.1, 90.0), "libero_10": (91.0, 86.0)}}  # (IDAGC, BAKU)


@dataclass(frozen=True)
class Table1Size:
    name: str
    demos_per_task: int
    image_size: int
    seeds: tuple[int, ...]
    eval_episodes: int  # per task per seed
    train_steps: int
    save_every: int  # lerobot-train --save_freq: a run cut by the end of a session resumes from its last save
    batch_size: int
    max_tasks_per_suite: int | None
    rows: tuple[str, ...] = tuple(ROWS)
    model: tuple[str, ...] = ()  # extra idagc flags (smaller nets on CPU)
    video: bool = True
    device: str = "cpu"


# The paper: 50 demonstrations, 128 px, 10 policies per task. This: 30 scripted demonstrations per solved task
# (init states 20..49), 3 seeds, 20 evaluation episodes per task per seed (init states 0..19).
PAPER_LIKE = Table1Size("paper", demos_per_task=30, image_size=128, seeds=(1000, 1001, 1002), eval_episodes=20,
                        train_steps=30000, save_every=5000, batch_size=64, max_tasks_per_suite=None, device="cuda")
# The CPU size: 3 training seeds, as every comparison here needs (a seed moves a task by tens of points).
CPU = Table1Size("cpu", demos_per_task=20, image_size=64, seeds=(1000, 1001, 1002), eval_episodes=10, train_steps=3000,
                 save_every=500, batch_size=16, max_tasks_per_suite=5,
                 model=("--policy.dim_model=128", "--policy.n_layers=4", "--policy.dim_feedforward=512",
                        "--policy.head_hidden_dim=256", "--policy.spatial_softmax_keypoints=32"))
# The test's end to end: one demonstration, 32 px, a few steps; proves the path, measures nothing.
TINY = Table1Size("tiny", demos_per_task=1, image_size=32, seeds=(1000,), eval_episodes=1, train_steps=2,
                  save_every=2, batch_size=2, max_tasks_per_suite=1, rows=("IDAGC (no force, no HIE) = BAKU",),
                  model=("--policy.dim_model=32", "--policy.n_layers=2", "--policy.n_heads=2",
                         "--policy.dim_feedforward=64", "--policy.head_hidden_dim=64",
                         "--policy.spatial_softmax_keypoints=8", "--policy.dropout=0.0"),
                  video=False)
SIZES = {s.name: s for s in (PAPER_LIKE, CPU, TINY)}


def solved_tasks(screen_files: list[Path], min_rate: float = 0.9) -> dict[str, list[int]]:
    """suite -> task ids the controller solved in >= min_rate of a full screen."""
    out: dict[str, list[int]] = {}
    for path in screen_files:
        data = json.loads(Path(path).read_text())
        for row in data["results"]:
            full = row["episodes"] == data["episodes"] and row["episodes"] > 0
            if full and row["successes"] / row["episodes"] >= min_rate:
                suite, _, tid = row["task"].partition(":")
                out.setdefault(suite, []).append(int(tid))
    return {suite: sorted(ids) for suite, ids in out.items()}


def _bin(name: str) -> str:
    return str(Path(sys.executable).with_name(name))


def record_command(suite: str, task_ids: list[int], size: Table1Size, root: Path) -> list[str]:
    cmd = [sys.executable, "-m", "idagc_bench.libero", "record", "--tasks", ",".join(f"{suite}:{i}" for i in task_ids),
           "--episodes", str(size.demos_per_task), "--root", str(root), "--repo-id", f"local/libero_scripted_{suite}",
           "--image-size", str(size.image_size)]
    return cmd + ([] if size.video else ["--no-video"])


def train_command(row: str, suite: str, size: Table1Size, data: Path, out: Path, seed: int) -> list[str]:
    flags = list(ROWS[row])
    if "--policy.type=idagc" in flags:
        flags += list(size.model)
    return [_bin(sizes.train_command(row)), *flags, f"--dataset.repo_id=local/libero_scripted_{suite}",
            f"--dataset.root={data}", "--dataset.use_imagenet_stats=false", f"--output_dir={out}",
            f"--steps={size.train_steps}", f"--batch_size={size.batch_size}", "--num_workers=0",
            f"--save_freq={size.save_every}", f"--log_freq={max(1, min(200, size.train_steps))}",
            "--policy.push_to_hub=false", f"--policy.device={size.device}", "--wandb.enable=false", f"--seed={seed}"]


def eval_command(suite: str, task_ids: list[int], size: Table1Size, checkpoint: Path, out: Path, seed: int,
                 episode_length: int | None = None) -> list[str]:
    cmd = [_bin("lerobot-eval"), f"--policy.path={checkpoint}", "--env.type=libero", f"--env.task={suite}",
           f"--env.task_ids=[{','.join(map(str, task_ids))}]", f"--env.observation_height={size.image_size}",
           f"--env.observation_width={size.image_size}", f"--eval.n_episodes={size.eval_episodes}",
           f"--eval.batch_size={min(size.eval_episodes, 10)}", "--eval.use_async_envs=false",
           f"--policy.device={size.device}",
           f"--output_dir={out}", f"--seed={seed}"]
    return cmd + ([f"--env.episode_length={episode_length}"] if episode_length else [])


@dataclass(frozen=True)
class Stage:
    name: str
    marker: Path  # exists once the stage is done
    command: list[str]
    run_dir: Path | None = None  # a training's output dir: resumed from its last save if it has one
    fresh_dir: Path | None = None  # what a cut run of the stage left (a half-written dataset): removed first
    needs: "Stage | None" = None  # the recording a training reads


def final_checkpoint(run: Path, size: Table1Size) -> Path:
    """lerobot-train's directory for the checkpoint of the last step."""
    from lerobot.common.train_utils import get_step_identifier  # imports torch: only when a plan is made

    return run / "checkpoints" / get_step_identifier(size.train_steps, size.train_steps) / "pretrained_model"


def plan(tasks: dict[str, list[int]], size: Table1Size, out: Path, episode_length: int | None = None):
    """The record stage of each suite, then one chain per (suite, row, seed): train, evaluate."""
    records, chains = [], []
    for suite, ids in tasks.items():
        ids = ids[: size.max_tasks_per_suite] if size.max_tasks_per_suite else ids
        data = out / "data" / suite
        record = Stage(f"record {suite}", data / "meta" / "scripted_libero.json",
                       record_command(suite, ids, size, data), fresh_dir=data)
        records.append(record)
        for row in size.rows:
            for seed in size.seeds:
                run = out / "train" / suite / f"{slug(row)}_seed_{seed}"
                ckpt = run / "checkpoints" / "last" / "pretrained_model"
                ev = out / "eval" / suite / f"{slug(row)}_seed_{seed}"
                chains.append([
                    Stage(f"train {row} {suite} seed {seed}", final_checkpoint(run, size) / "config.json",
                          train_command(row, suite, size, data, run, seed), run_dir=run, needs=record),
                    Stage(f"eval {row} {suite} seed {seed}", ev / "eval_info.json",
                          eval_command(suite, ids, size, ckpt, ev, seed + 100000, episode_length))])
    return records, chains


def _command(stage: Stage) -> list[str]:
    """A training that an earlier call left unfinished continues from its last save (lerobot-train wants a new
    output dir otherwise); any other stage starts over."""
    if stage.fresh_dir is not None and stage.fresh_dir.exists():
        shutil.rmtree(stage.fresh_dir)
    if stage.run_dir is not None and stage.run_dir.exists():
        saved = stage.run_dir / "checkpoints" / "last" / "pretrained_model" / "train_config.json"
        if saved.is_file():
            return [stage.command[0], f"--config_path={saved}", "--resume=true"]
        shutil.rmtree(stage.run_dir)
    return stage.command


def _only_final_checkpoint(stage: Stage) -> None:
    """Drop the saves kept only for resuming (a CPU run's optimizer state is most of its size)."""
    if stage.run_dir is None:
        return
    final = stage.marker.parent.parent.name
    for step_dir in (stage.run_dir / "checkpoints").glob("[0-9]*"):
        if step_dir.name != final:
            shutil.rmtree(step_dir)


def run(records: list[Stage], chains: list[list[Stage]], log, runner: Runner, jobs: int = 1,
        on_done=None) -> None:
    """The records that an unfinished chain reads, in order, then the train-evaluate chains, `jobs` at a time
    (each runs one thread). A chain whose last stage is done is skipped whole (its evaluation may be a kept
    one); `on_done(chain)` follows each chain this call finishes. Each stage's output is appended to the
    runner's `logs/<stage>.log` as it runs (a resumed training keeps the log of its first part), and its command
    goes into the runner's ledger."""
    lock = threading.Lock()

    def say(message: str) -> None:
        with lock:
            log(message)

    def run_stages(stages: list[Stage]) -> None:
        for stage in stages:
            if stage.marker.exists():
                say(f"[done] {stage.name}")
                continue
            cmd = _command(stage)
            name = slug(stage.name)
            say(f"[run] {stage.name} (log {runner.logs / f'{name}.log'}): {' '.join(cmd)}")
            start = time.perf_counter()
            runner.run(name, cmd, append=True)
            _only_final_checkpoint(stage)
            say(f"[ok] {stage.name} in {time.perf_counter() - start:.0f} s")

    def run_chain(chain: list[Stage]) -> None:
        if chain[-1].marker.exists():
            for stage in chain:
                say(f"[done] {stage.name}" if stage.marker.exists() else
                    f"[skipped] {stage.name}: its chain's evaluation is done")
            return
        run_stages(chain)
        if on_done is not None:
            on_done(chain)

    readers = {id(r): [c for c in chains if any(s.needs is r for s in c)] for r in records}
    for record in records:
        if readers[id(record)] and all(c[-1].marker.exists() for c in readers[id(record)]):
            say(f"[skipped] {record.name}: every chain that reads it is done")
        else:
            run_stages([record])
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for future in [pool.submit(run_chain, chain) for chain in chains]:
            future.result()


# What a chain's evaluation depends on besides its commands: the code that makes the demonstrations (with the
# CLI, whose defaults such as the first init state are not in the record command; not this module, whose tables
# may change without changing a number), the policy's, and the versions of what simulates and trains.
RECORDING_SOURCES = ("idagc_bench.libero.cli", "idagc_bench.libero.controller", "idagc_bench.libero.record",
                     "idagc_bench.libero.sim")
LIBERO_VERSIONS = (*kept_runs.VERSIONS, "robosuite", "hf-libero")
EVAL_OVERALL = ("pc_success", "n_episodes", "avg_max_reward")  # all that collect and a reader of the table need


def fingerprint(chain: list[Stage], out: Path) -> dict:
    """Everything a chain's evaluation depends on, without this machine's paths (the program's folder, OUT):
    two chains with equal fingerprints are the same experiment, since recording, training and evaluation are
    seeded."""
    train, evaluate = chain

    def portable(cmd: list[str]) -> list[str]:
        return [Path(cmd[0]).name, *(arg.replace(str(out), "OUT") for arg in cmd[1:])]

    policy_type = next(a.split("=", 1)[1] for a in train.command if a.startswith("--policy.type="))
    return {"record": portable(train.needs.command), "train": portable(train.command),
            "eval": portable(evaluate.command),
            "code": {m: kept_runs.source_hash(m) for m in (*RECORDING_SOURCES, *kept_runs.POLICY_SOURCES[policy_type])},
            "versions": {p: kept_runs.version_of(p) for p in LIBERO_VERSIONS}}


def kept_path(kept: Path, chain: list[Stage]) -> Path:
    run = chain[-1].marker.parent  # OUT/eval/<suite>/<row>_seed_<seed>
    return kept / f"{run.parent.name}_{run.name}.json"


def restore_kept(chains: list[list[Stage]], kept: Path, out: Path, log) -> None:
    """Each unfinished chain with a kept evaluation of the same fingerprint gets its eval_info.json back, so
    `run` skips it (and the recording once no chain reads it): a table measured across sessions whose
    machines keep nothing but git."""
    for chain in chains:
        if chain[-1].marker.exists():
            continue
        entry, why = kept_runs.load_file(kept_path(kept, chain), fingerprint(chain, out), ("eval_info",))
        if entry is None:
            log(f"[to run] {chain[-1].name}: {why}")
            continue
        chain[-1].marker.parent.mkdir(parents=True, exist_ok=True)
        chain[-1].marker.write_text(json.dumps(entry["eval_info"], indent=1))
        log(f"[kept] {chain[-1].name}: taken from {why}")


def save_kept(chain: list[Stage], kept: Path, out: Path) -> Path:
    """Keep a finished chain's per-episode successes under its fingerprint (a small JSON to commit)."""
    info = json.loads(chain[-1].marker.read_text())
    eval_info = {"overall": {k: info["overall"][k] for k in EVAL_OVERALL if k in info["overall"]},
                 "per_task": [{**{k: t[k] for k in ("task_group", "task_id") if k in t},
                               "metrics": {"successes": t["metrics"]["successes"]}} for t in info["per_task"]]}
    return kept_runs.save_file(kept_path(kept, chain), fingerprint(chain, out), {"eval_info": eval_info},
                               {"stage": chain[-1].name})


def collect(tasks: dict[str, list[int]], size: Table1Size, out: Path) -> dict:
    """Success per row and suite: the mean over seeds of the pc_success over the suite's tasks, each seed's, and
    the 95 % interval that resamples seeds, then episodes (`results.bootstrap_interval`)."""
    table = {}
    for suite in tasks:
        for row in size.rows:
            rates, episodes = [], []
            for seed in size.seeds:
                info = out / "eval" / suite / f"{slug(row)}_seed_{seed}" / "eval_info.json"
                if info.exists():
                    data = json.loads(info.read_text())
                    rates.append(data["overall"]["pc_success"])
                    episodes.append([int(s) for t in data["per_task"] for s in t["metrics"]["successes"]])
            if rates:
                table.setdefault(row, {})[suite] = {"pc_success": sum(rates) / len(rates), "seeds": rates,
                                                    "ci95": bootstrap_interval(episodes)}
    return table


def markdown(table: dict, tasks: dict[str, list[int]], size: Table1Size) -> str:
    suites = list(tasks)
    lines = [f"LIBERO analog of Table I ({size.name}: {size.demos_per_task} scripted demos per task, "
             f"{size.image_size} px, {len(size.seeds)} seed(s), {size.eval_episodes} episodes per task per seed); "
             "success %, mean [95 % interval] (each seed)", "",
             "| method | " + " | ".join(f"{s} ({len(tasks[s])} tasks)" for s in suites) + " |",
             "|---" * (len(suites) + 1) + "|"]
    for row, cells in table.items():
        vals = []
        for s in suites:
            c = cells.get(s)
            vals.append("-" if c is None else f"{c['pc_success']:.1f} [{c['ci95'][0]:.1f}, {c['ci95'][1]:.1f}] ("
                        + " / ".join(f"{r:.0f}" for r in c["seeds"]) + ")")
        lines.append(f"| {row} | " + " | ".join(vals) + " |")
    lines += ["", "Paper (all tasks, 50 human demos): IDAGC 91.1 / 91.0 %, BAKU 90 / 86 % (LIBERO-90 / LIBERO-10)."]
    return "\n".join(lines) + "\n"


def add_arguments(parser) -> None:
    parser.add_argument("--screen", nargs="+", required=True, help="screen JSONs of `screen --out`")
    parser.add_argument("--out", required=True)
    parser.add_argument("--size", choices=sorted(SIZES), default="cpu")
    parser.add_argument("--min-rate", type=float, default=0.9)
    parser.add_argument("--plan", action="store_true", help="print the stages and exit")
    parser.add_argument("--episode-length", type=int, help="cap on eval steps (default: LeRobot's per suite)")
    parser.add_argument("--jobs", type=int, default=1, help="trainings and evaluations side by side (one core each)")
    parser.add_argument("--kept-runs", help="folder of finished evaluations to take, and keep new ones in, while "
                                            "their fingerprint matches (e.g. docs/results/libero/runs, to commit)")


def main(args) -> int:
    size = SIZES[args.size]
    tasks = solved_tasks([Path(p) for p in args.screen], args.min_rate)
    if not tasks:
        print("no task passed the screen", file=sys.stderr)
        return 1
    out = Path(args.out)
    records, chains = plan(tasks, size, out, args.episode_length)
    if args.plan:
        for stage in records + [stage for chain in chains for stage in chain]:
            print(f"# {stage.name}{'  (done)' if stage.marker.exists() else ''}\n{' '.join(stage.command)}")
        return 0

    def log(message: str) -> None:
        print(message, flush=True)

    kept = Path(args.kept_runs) if args.kept_runs else None
    if kept is not None:
        restore_kept(chains, kept, out, log)
    run(records, chains, log, Runner(out), args.jobs,
        on_done=None if kept is None else lambda chain: log(f"[kept] {save_kept(chain, kept, out)}"))
    table = collect(tasks, size, out)
    (out / "table1.json").write_text(json.dumps({"size": size.name, "tasks": tasks, "table": table}, indent=1))
    (out / "table1.md").write_text(markdown(table, tasks, size))
    print(markdown(table, tasks, size))
    return 0

