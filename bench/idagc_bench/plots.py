"""The report's figures (PNG, matplotlib's Agg backend: no display needed)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _save(fig, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def loss_curve(rows: list[dict], path: Path) -> Path:
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for key in ("loss", "bc", "recon", "kl", "mode_ce"):
        points = [(r["step"], r[key]) for r in rows if key in r]
        if points:
            ax.plot(*zip(*points), label=key)
    ax.set(xlabel="training step", ylabel="value", yscale="log", title="lerobot-train IDAGC losses")
    ax.legend()
    return _save(fig, path)


def success_curve(points: list[dict], path: Path) -> Path:
    """points [{"step", "task", "success"}]: success % of the run's checkpoints against the training step."""
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for task in sorted({p["task"] for p in points}):
        steps, values = zip(*sorted((p["step"], p["success"]) for p in points if p["task"] == task))
        ax.plot(steps, values, "o-", label=task.removesuffix("-v0"))
    ax.set(xlabel="training step", ylabel="success (%)", ylim=(-5, 105), title="lerobot-eval success while training")
    ax.legend()
    return _save(fig, path)


def success_bars(success: dict[str, dict[str, float]], path: Path) -> Path:
    """success[method][task] in %."""
    methods = list(success)
    tasks = sorted({t for m in success.values() for t in m})
    fig, ax = plt.subplots(figsize=(1.8 + 1.6 * len(tasks), 3.5))
    width = 0.8 / max(1, len(methods))
    for i, method in enumerate(methods):
        values = [success[method].get(t, np.nan) for t in tasks]
        ax.bar(np.arange(len(tasks)) + i * width, values, width, label=method)
    ax.set_xticks(np.arange(len(tasks)) + width * (len(methods) - 1) / 2, [t.removesuffix("-v0") for t in tasks])
    ax.set(ylabel="success (%)", ylim=(0, 105), title="lerobot-eval success per task")
    ax.legend()
    return _save(fig, path)


def error_after_change(change: dict, path: Path) -> Path:
    """change[method]["curve"]: [{t_s, error_mm}] after an intent change, one line per method."""
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for name, entry in change.items():
        if entry["curve"]:
            ax.plot([r["t_s"] for r in entry["curve"]], [r["error_mm"] for r in entry["curve"]], "o-", label=name)
    ax.set(xlabel="time since the intent change (s)", ylabel="error over the next 0.5 s (mm)",
           title="intent estimation after a change of intent")
    ax.legend(fontsize=7)
    return _save(fig, path)


def intent_around_change(true: np.ndarray, predictions: dict[str, np.ndarray], history: np.ndarray,
                         path: Path, title: str) -> Path:
    """Fig. 4d: a frame's past hand track, its true future and each method's predicted future (x-z and y-z)."""
    fig, axes = plt.subplots(1, 2, figsize=(9, 4))
    for ax, (a, b, names) in zip(axes, ((0, 2, "xz"), (1, 2, "yz")), strict=True):
        ax.plot(history[:, a], history[:, b], color="0.5", lw=2, label="past (observed)")
        ax.plot(true[:, a], true[:, b], color="k", lw=2, label="true future")
        for name, pred in predictions.items():
            ax.plot(pred[:, a], pred[:, b], "--", lw=1.5, label=name)
        ax.set(xlabel=f"{names[0]} (m)", ylabel=f"{names[1]} (m)")
        ax.set_aspect("equal", adjustable="datalim")
    axes[0].legend(fontsize=7)
    fig.suptitle(title)
    return _save(fig, path)
