"""Ctrl-C and ``kill -TERM`` as a request the run loop reads between ticks.

Python's default SIGINT handler raises KeyboardInterrupt wherever the main thread is, including
inside a numba kernel, where it surfaces as a SystemError and a traceback; SIGTERM has no handler
at all and kills the process before the recording's footer is written. Here both only set a flag:
the runner ends the run at the next tick, the recorders close as for any other end, and the CLI
exits with 128 + the signal number (130, 143). A second signal of the same kind while the first is
being handled raises KeyboardInterrupt, for a run stuck where it does not tick.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopRequest:
    """The first catchable stop signal received, if any."""

    def __init__(self):
        self.signal: signal.Signals | None = None

    def __call__(self) -> str | None:
        """Why the run should stop now (the signal's name), or None."""
        return None if self.signal is None else self.signal.name

    @property
    def exit_code(self) -> int:
        return 128 + int(self.signal) if self.signal is not None else 0

    def _handle(self, signum: int, _frame) -> None:
        if self.signal is not None and int(self.signal) == signum:
            raise KeyboardInterrupt
        self.signal = signal.Signals(signum)


@contextmanager
def stop_on_signals() -> Iterator[StopRequest]:
    """Turn SIGINT and SIGTERM into a :class:`StopRequest` for the duration of the block (only
    the main thread can install handlers; elsewhere the request simply never fires)."""
    request = StopRequest()
    if threading.current_thread() is not threading.main_thread():
        yield request
        return
    previous = {sig: signal.signal(sig, request._handle) for sig in SIGNALS}
    try:
        yield request
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
