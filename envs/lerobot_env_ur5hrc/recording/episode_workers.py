"""Expert episodes simulated in a worker process while the recorder writes the previous ones.

Simulating an episode and writing it (PNG encoding, LeRobot's per-episode statistics) take about the same
time, so a simulator process beside the writer nearly halves a recording on two cores. An episode depends
only on its seed, not on the episodes its env ran before, so the dataset is the same as a serial recording's.

The worker is `python -m` this module, fed pickled attempts on stdin and answering pickled episodes on
stdout: unlike a multiprocessing pool it neither re-imports the caller's main module (seconds of torch and
LeRobot imports, and a script without a `__main__` guard would run again) nor copies its threads and OpenGL
state as a fork would.
"""

import os
import pickle
import signal
import subprocess
import sys
import traceback
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from itertools import islice

from .rollout import Episode, run_episode
from .simulators import SimulatorPool

# Episodes simulated ahead of the writer: enough to keep the worker busy, few enough that a slow writer
# does not pile up episodes (each holds all its camera frames) in memory.
LOOKAHEAD = 2


@dataclass(frozen=True)
class Attempt:
    task: str
    profile: str
    seed: int
    action_noise: float
    settle_steps: int


class WorkerError(RuntimeError):
    """The simulator worker failed; the message holds its traceback."""


def simulated_episodes(attempts: Iterable[Attempt], image_size: int) -> Iterator[tuple[Attempt, Episode]]:
    """(attempt, episode) in the attempts' order; closing the iterator stops the worker."""
    attempts = iter(attempts)
    worker = subprocess.Popen([sys.executable, "-m", __name__, str(image_size)], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE)
    pending = []
    try:
        for attempt in islice(attempts, LOOKAHEAD):
            _send(worker, attempt)
            pending.append(attempt)
        while pending:
            episode = _receive(worker)
            attempt = pending.pop(0)
            following = next(attempts, None)
            if following is not None:
                _send(worker, following)
                pending.append(following)
            yield attempt, episode
    finally:
        if pending:  # stopped early: the episodes in flight are not wanted
            worker.kill()
        else:
            worker.stdin.close()  # the worker ends at the end of its input
        worker.wait()
        worker.stdout.close()
        if not worker.stdin.closed:
            worker.stdin.close()


def _send(worker: subprocess.Popen, attempt: Attempt) -> None:
    pickle.dump(attempt, worker.stdin)
    worker.stdin.flush()


def _receive(worker: subprocess.Popen) -> Episode:
    try:
        status, payload = pickle.load(worker.stdout)
    except EOFError:
        raise WorkerError(f"the simulator worker exited with code {worker.wait()} (its error is above)") from None
    if status == "error":
        raise WorkerError(f"the simulator worker failed:\n{payload}")
    return payload


def _serve(image_size: int) -> None:
    # Ctrl-C and a closed terminal reach the whole process group: the recorder handles them and ends us.
    for signum in (signal.SIGINT, signal.SIGHUP):
        signal.signal(signum, signal.SIG_IGN)
    replies = os.fdopen(os.dup(sys.stdout.fileno()), "wb")
    sys.stdout = sys.stderr  # anything a library prints must not corrupt the replies
    simulators = SimulatorPool(image_size)
    try:
        while True:
            try:
                attempt = pickle.load(sys.stdin.buffer)
            except EOFError:
                return
            try:
                env, expert = simulators.get(attempt.task, attempt.profile)
                reply = ("ok", run_episode(env, expert, seed=attempt.seed, action_noise=attempt.action_noise,
                                           settle_steps=attempt.settle_steps))
            except Exception:
                reply = ("error", traceback.format_exc())
            pickle.dump(reply, replies, protocol=pickle.HIGHEST_PROTOCOL)
            replies.flush()
    finally:
        simulators.close()


if __name__ == "__main__":
    _serve(int(sys.argv[1]))
