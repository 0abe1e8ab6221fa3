"""Stop signals as Ctrl-C, held back while an episode is being written, so that no way of stopping the
recorder (Ctrl-C, `kill`, `timeout`, a job scheduler, a closed terminal) leaves half an episode or an
unfinalized dataset: the recorder catches the KeyboardInterrupt and finalizes every finished episode.
"""

import signal
import threading
from contextlib import contextmanager

# SIGTERM: kill, timeout, job schedulers; SIGHUP: the terminal closed. Both would end Python at once.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


class Interrupted(KeyboardInterrupt):
    """A stop signal, raised as KeyboardInterrupt so that every Ctrl-C path handles it."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


@contextmanager
def _handling(handler):
    if threading.current_thread() is not threading.main_thread():
        yield  # signal handlers can only be installed from the main thread
        return
    # An ignored signal stays ignored: `nohup` ignores SIGHUP, a shell's `&` SIGINT, and they must not stop us.
    wanted = [signum for signum in STOP_SIGNALS if signal.getsignal(signum) is not signal.SIG_IGN]
    previous = {signum: signal.signal(signum, handler) for signum in wanted}
    try:
        yield
    finally:
        for signum, old in previous.items():
            signal.signal(signum, old)


@contextmanager
def stop_signals_interrupt():
    """Inside the block SIGTERM and SIGHUP raise KeyboardInterrupt (Interrupted) as SIGINT does.

    A signal that lands inside a C call can surface as that call's own error instead: ctypes (MuJoCo's EGL
    binding) rewrites an exception raised while it converts arguments into `ctypes.ArgumentError("argument 1:
    Interrupted: SIGTERM")`. Such an error is turned back into the stop it is.
    """
    raised = []

    def handler(signum, frame):
        raised.append(signum)
        raise Interrupted(signum)

    try:
        with _handling(handler):
            yield
    except Exception as error:
        if raised and Interrupted.__name__ in str(error):
            raise Interrupted(raised[-1]) from error
        raise


@contextmanager
def interrupts_deferred():
    """Run the block to its end; a stop signal that arrives meanwhile is raised as Interrupted afterwards."""
    received = []
    with _handling(lambda signum, frame: received.append(signum)):
        yield
    if received:
        raise Interrupted(received[0])
