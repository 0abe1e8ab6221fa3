"""Hold Ctrl-C back while an episode is being written, so an interrupt never leaves half an episode."""

import signal
import threading
from contextlib import contextmanager


@contextmanager
def interrupts_deferred():
    """Run the block to its end; a SIGINT that arrives meanwhile is raised as KeyboardInterrupt afterwards."""
    if threading.current_thread() is not threading.main_thread():
        yield  # signal handlers can only be installed from the main thread
        return
    received = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: received.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if received:
        raise KeyboardInterrupt
