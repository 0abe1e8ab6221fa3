"""The loss curve of a `lerobot-train` run, read back from its log lines (`step:1K ... loss:0.123 kl:...`)."""

import re
from pathlib import Path

_STEP = re.compile(r"\bstep:(\d+(?:\.\d+)?)([KMB]?)\s")
_PAIR = re.compile(r"(?<!\S)([a-z_/]+):(-?\d+(?:\.\d+)?(?:e-?\d+)?)\b")
_SCALE = {"": 1, "K": 1e3, "M": 1e6, "B": 1e9}
_COUNTERS = {"step", "smpl", "ep", "epch"}


def parse_train_log(path: str | Path) -> list[dict]:
    """One dict per logged line: {"step": int, "loss": float, ...} for every numeric metric on the line."""
    rows = []
    for line in Path(path).read_text(errors="replace").splitlines():
        step = _STEP.search(line)
        if not step or "loss:" not in line:
            continue
        row = {"step": int(float(step.group(1)) * _SCALE[step.group(2)])}
        row.update({k: float(v) for k, v in _PAIR.findall(line[step.end():]) if k not in _COUNTERS})
        rows.append(row)
    return rows
