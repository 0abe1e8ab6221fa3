"""SIGTERM and SIGHUP stop the recorder as Ctrl-C does: every finished episode is kept and loads."""

import ctypes
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from lerobot.datasets.lerobot_dataset import LeRobotDataset

from lerobot_env_ur5hrc.recording.interrupts import interrupts_deferred, stop_signals_interrupt
from lerobot_env_ur5hrc.recording.manifest import RecordingManifest
from lerobot_env_ur5hrc.recording.record import main as record_main

BIN = Path(sys.executable).parent
STOP_SIGNALS = [signal.SIGINT, signal.SIGTERM, signal.SIGHUP]


def skip_if_ignored(signum: int) -> None:
    if signal.getsignal(signum) is signal.SIG_IGN:  # the recorder rightly keeps ignoring it then
        pytest.skip(f"this process ignores {signal.Signals(signum).name} (nohup, a background job)")


@pytest.mark.parametrize("signum", STOP_SIGNALS, ids=lambda s: signal.Signals(s).name)
def test_a_stop_signal_while_writing_is_raised_once_the_write_is_done(signum):
    skip_if_ignored(signum)
    before = signal.getsignal(signum)
    finished = []
    with pytest.raises(KeyboardInterrupt) as stopped, interrupts_deferred():
        signal.raise_signal(signum)
        finished.append(True)
    assert finished and stopped.value.signum == signum
    assert signal.getsignal(signum) is before


@pytest.mark.parametrize("signum", STOP_SIGNALS, ids=lambda s: signal.Signals(s).name)
def test_a_stop_signal_between_writes_raises_keyboard_interrupt(signum):
    skip_if_ignored(signum)
    reached = []
    with pytest.raises(KeyboardInterrupt) as stopped, stop_signals_interrupt():
        signal.raise_signal(signum)
        reached.append(True)
    assert not reached and stopped.value.signum == signum


def test_a_stop_signal_inside_a_ctypes_call_is_still_the_stop():
    """ctypes rewrites an exception raised while it converts an argument (where a signal handler can run)
    into ctypes.ArgumentError; the recorder must still see the stop, not crash with exit code 1."""
    skip_if_ignored(signal.SIGTERM)

    class SignalledArgument:
        @property
        def _as_parameter_(self):
            signal.raise_signal(signal.SIGTERM)
            return 0

    with pytest.raises(KeyboardInterrupt) as stopped, stop_signals_interrupt():
        ctypes.CDLL(None).abs(SignalledArgument())
    assert stopped.value.signum == signal.SIGTERM
    assert isinstance(stopped.value.__cause__, ctypes.ArgumentError)
    with pytest.raises(ctypes.ArgumentError), stop_signals_interrupt():  # no signal: the error stays itself
        ctypes.CDLL(None).abs(object())


def wait_for_kept_episodes(process: subprocess.Popen, log: Path, count: int, timeout: float = 120) -> None:
    """Poll the recorder's progress bar ("k/N" on stderr) until it shows `count` kept episodes."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        shown = [int(k) for k in re.findall(r"(\d+)/50 \[", log.read_text())]
        if shown and max(shown) >= count:
            return
        assert process.poll() is None, log.read_text()[-2000:]
        time.sleep(0.2)
    process.kill()
    raise AssertionError(f"no {count} episodes within {timeout} s: {log.read_text()[-2000:]}")


def test_sigterm_after_two_episodes_leaves_a_loadable_recording_that_resumes(tmp_path):
    root, log = tmp_path / "terminated", tmp_path / "stderr.txt"
    arguments = ["--task", "RemoteHandover-v0", "--root", str(root), "--repo-id", "local/terminated",
                 "--image-size", "32", "--no-video"]
    with log.open("w") as stderr:
        process = subprocess.Popen([str(BIN / "ur5hrc-record"), *arguments, "--episodes", "50"],
                                   stdout=subprocess.DEVNULL, stderr=stderr)
        wait_for_kept_episodes(process, log, 2)
        process.send_signal(signal.SIGTERM)
        assert process.wait(timeout=60) == 128 + signal.SIGTERM
    assert "interrupted (SIGTERM)" in log.read_text()
    kept = len(RecordingManifest.read(root).episodes)
    assert kept >= 2 and LeRobotDataset("local/terminated", root=root).num_episodes == kept

    assert record_main([*arguments, "--episodes", "1", "--resume"]) == 0
    seeds = [episode.seed for episode in RecordingManifest.read(root).episodes]
    assert LeRobotDataset("local/terminated", root=root).num_episodes == kept + 1 == len(set(seeds))


def test_an_ignored_signal_stays_ignored():  # `nohup ur5hrc-record ...` must survive the terminal closing
    before = signal.signal(signal.SIGHUP, signal.SIG_IGN)
    try:
        with stop_signals_interrupt():
            signal.raise_signal(signal.SIGHUP)
            assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGHUP, before)
