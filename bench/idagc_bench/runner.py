"""Runs the report's stages as real CLI calls, logging each one, so every number has its command."""

from __future__ import annotations

import json
import os
import shlex
import subprocess
import sys
import threading
import time
from pathlib import Path

BIN = Path(sys.executable).parent


class StageFailed(RuntimeError):
    pass


class Runner:
    """Keeps OUT/commands.json: each command with its log file, exit code and duration."""

    def __init__(self, out: Path):
        self.out = out
        self.logs = out / "logs"
        self.logs.mkdir(parents=True, exist_ok=True)
        self.ledger = out / "commands.json"
        self._ledger_lock = threading.Lock()  # the report runs commands side by side from threads

    def run(self, name: str, args: list[str], threads: int | None = None, log: str | None = None,
            append: bool = False) -> None:
        """Run `args` (first item a console script of this venv), output to OUT/logs/<log or name>.log.

        `threads` sets OMP_NUM_THREADS for this command (and the ledger says so); None keeps the caller's or 1.
        `append` adds to the log instead of replacing it (a resumed training continues its run's log). No stage
        reads the terminal (`import libero.libero` asks on stdin when its config is missing): stdin is empty.
        """
        args = [str(BIN / args[0]) if (BIN / args[0]).exists() else args[0], *args[1:]]
        log = self.logs / f"{log or name}.log"
        env = {**os.environ, "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS", "1"),
               "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"), "HF_HUB_OFFLINE": os.environ.get("HF_HUB_OFFLINE", "1")}
        prefix = ""
        if threads is not None:
            env["OMP_NUM_THREADS"], prefix = str(threads), f"OMP_NUM_THREADS={threads} "
        start = time.time()
        with open(log, "a" if append else "w") as f:
            rc = subprocess.run(args, stdin=subprocess.DEVNULL, stdout=f, stderr=subprocess.STDOUT, env=env).returncode
        self._record({"stage": name, "command": prefix + shlex.join(args), "log": str(log.relative_to(self.out)),
                      "exit_code": rc, "seconds": round(time.time() - start, 1)})
        if rc != 0:
            tail = "".join(log.read_text(errors="replace").splitlines(keepends=True)[-25:])
            raise StageFailed(f"stage {name!r} failed (exit {rc}); last lines of {log}:\n{tail}")

    def note(self, name: str, what: str, seconds: float) -> None:
        """Record an in-process stage (no command line) in the ledger."""
        self._record({"stage": name, "command": what, "exit_code": 0, "seconds": round(seconds, 1)})

    @property
    def commands(self) -> list[dict]:
        """The ledger as it is on disk: two reports sharing OUT (e.g. the ablations trained beside the main
        run) keep each other's entries."""
        return json.loads(self.ledger.read_text()) if self.ledger.is_file() else []

    def _record(self, entry: dict) -> None:
        """A stage run again replaces its earlier entry: the ledger lists what made the current outputs."""
        with self._ledger_lock:
            commands = [c for c in self.commands if c["stage"] != entry["stage"]] + [entry]
            partial = self.ledger.with_suffix(".partial")  # a report killed mid-write keeps the old ledger
            partial.write_text(json.dumps(commands, indent=2) + "\n")
            partial.replace(self.ledger)
