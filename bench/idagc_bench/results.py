"""results.json: every number of a report in one machine-readable file beside index.md.

README's results table is made from it (`markdown_success_table`), so the numbers a user reads are the
ones a run wrote, with the commit and command that produced them.
"""

from __future__ import annotations

import functools
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

SCHEMA_VERSION = 1
BOOTSTRAP_RESAMPLES = 2000
INTENT_METRICS = ("e_avg_mm", "e_max_mm", "ade_0.1s_mm", "fde_0.1s_mm", "ade_0.5s_mm", "fde_0.5s_mm", "ade_1s_mm",
                  "fde_1s_mm", "min_ade_1s_mm")
PHRI_METRICS = ("theta_deg", "i_asst_n", "mu", "w_j", "w_pos_j", "success_rate", "episodes")
WRITING_METRICS = (*PHRI_METRICS, "handed_over", "tracking_error_mm", "switch_latency_steps", "missed_switches")
SEEDED_ROW = re.compile(r"^(?P<method>.*) \(seed (?P<seed>\d+)\)$")


@functools.cache
def commit() -> str:
    """The commit of the code that ran, '+dirty' when the work tree had changes, 'unknown' outside git.
    Cached: `idagc-report` asks at its start, so a commit made while it runs is not the one named."""
    try:
        here = Path(__file__).parent
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, check=True)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=here,
                               capture_output=True, text=True, check=True).stdout.strip()
        return sha.stdout.strip() + ("+dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def bootstrap_means(per_seed: list[list[int]], resamples: int = BOOTSTRAP_RESAMPLES, seed: int = 0) -> np.ndarray:
    """(resamples,) success rates (0-1) over training seeds and episodes: resample the seeds, then the
    episodes within each drawn seed, so both the run-to-run and the episode-to-episode spread count."""
    rng = np.random.default_rng(seed)
    episodes = [np.asarray(e, dtype=float) for e in per_seed if len(e)]
    if not episodes:
        return np.full(resamples, np.nan)
    means = np.empty(resamples)
    for i in range(resamples):
        drawn = rng.integers(len(episodes), size=len(episodes))
        means[i] = np.mean([rng.choice(episodes[d], size=len(episodes[d])).mean() for d in drawn])
    return means


def bootstrap_interval(per_seed: list[list[int]], resamples: int = BOOTSTRAP_RESAMPLES, seed: int = 0) -> list[float]:
    """95 % interval of the success rate (%) from `bootstrap_means`."""
    low, high = np.percentile(bootstrap_means(per_seed, resamples, seed), [2.5, 97.5]) * 100
    return [float(low), float(high)]


def success_by_method(evaluations: dict, train_seed: int) -> dict:
    """{row: {task: {success, progress, episodes}}} -> {method: {task: {per_seed, mean}}}, rows of one method
    trained with other seeds ("IDAGC (seed 1001)") grouped under it."""
    grouped: dict[str, dict[int, dict]] = {}
    for row, per_task in evaluations.items():
        match = SEEDED_ROW.match(row)
        method, seed = (match["method"], int(match["seed"])) if match else (row, train_seed)
        grouped.setdefault(method, {})[seed] = per_task
    methods = {}
    for method, seeds in grouped.items():
        tasks = next(iter(seeds.values()))
        methods[method] = {}
        for task in tasks:
            per_seed = {str(seed): seeds[seed][task] for seed in sorted(seeds)}
            mean = {key: float(np.mean([r[key] for r in per_seed.values()])) for key in ("success", "progress")}
            mean["episodes"] = int(sum(r["episodes"] for r in per_seed.values()))
            mean["ci95"] = bootstrap_interval([r.get("episode_successes", []) for r in per_seed.values()])
            methods[method][task] = {"per_seed": per_seed, "mean": mean}
    return methods


def build_results(size, evaluations: dict, intent: dict, phri: dict, train_seed: int, curve: list[dict],
                  command: list[str] | None = None, writing: dict | None = None, taken_from: dict | None = None) -> dict:
    """`writing`: stage_writing's result; its rows are [] where the stage was skipped. `taken_from`: {row: the
    kept run it was taken from} for rows this run did not train (idagc-report --kept-runs)."""
    return {
        "schema_version": SCHEMA_VERSION,
        "commit": commit(),
        "command": " ".join(command if command is not None else ["idagc-report", *sys.argv[1:]]),
        "size": size.name,
        "seeds": {"train": [train_seed, *size.repeat_seeds], "eval_from": size.eval_seed,
                  "record_from": size.record_seed},
        "success": success_by_method(evaluations, train_seed),
        "kept_runs": taken_from or {},
        "curve": curve,
        "intent": [{"method": r["method"], "slice": r["slice"], "frames": r["frames"],
                    **{k: r[k] for k in INTENT_METRICS if k in r}} for r in intent["rows"]],
        # {method: {slice: {ratio, headroom_closed, why}}}: against the best baseline and the privileged oracle
        "intent_headroom": intent.get("headroom", {}),
        "intent_paper_protocol": intent.get("paper", {}).get("rows", []),
        "intent_change": intent.get("change", {}),
        "phri": [{"method": r["method"], "profile": r["profile"], **{k: r[k] for k in PHRI_METRICS if k in r}}
                 for r in phri["rows"]],
        "writing": [{"method": r["method"], "profile": r["profile"], **{k: r[k] for k in WRITING_METRICS if k in r}}
                    for r in (writing or {}).get("rows", [])],
    }


def write_results(path: Path, results: dict) -> Path:
    path.write_text(json.dumps(results, indent=1) + "\n")
    return path


def markdown_success_table(results: dict) -> str:
    """Success % per method and task: the mean over training seeds [its 95 % interval] (each seed's value)."""
    methods = results["success"]
    tasks = list(dict.fromkeys(t for per_task in methods.values() for t in per_task))
    lines = ["| method | " + " | ".join(t.removesuffix("-v0") for t in tasks) + " |", "|---|" + "---|" * len(tasks)]
    for method, per_task in methods.items():
        cells = []
        for task in tasks:
            if task not in per_task:
                cells.append("-")
                continue
            entry = per_task[task]
            seeds = " / ".join(f"{r['success']:.0f}" for r in entry["per_seed"].values())
            low, high = entry["mean"].get("ci95", [float("nan")] * 2)
            interval = f" [{low:.0f}, {high:.0f}]" if np.isfinite(low) else ""
            cells.append(f"{entry['mean']['success']:.0f}{interval}" + (f" ({seeds})" if len(entry["per_seed"]) > 1 else ""))
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """`python -m idagc_bench.results report/results.json`: the README's success table."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m idagc_bench.results RESULTS_JSON", file=sys.stderr)
        return 2
    results = json.loads(Path(args[0]).read_text())
    print(f"{markdown_success_table(results)}\n\n`{results['command']}` at {results['commit'][:12]}, "
          f"size {results['size']}, training seeds {', '.join(map(str, results['seeds']['train']))}.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
