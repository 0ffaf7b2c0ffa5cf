"""SIGINT and SIGTERM as a request to stop, carried out on a thread of its own, never inside the handler.

rospy's own handler runs the whole shutdown (unregistering from the master, closing every connection)
inside the signal handler, that is on the main thread, between two bytecodes of whatever it was doing.
A node whose main thread publishes (the simulator's clock loop, the driver's odometry, the reasoner's
actions) can be interrupted while it holds one of rospy's locks, such as a connection queue's, which is
not reentrant: the shutdown then waits for a lock its own thread holds, and the node never exits.
Here the signal only wakes a daemon thread (through Python's wakeup fd, written by the C-level handler
in whichever thread the kernel picked, so even a main thread blocked in C cannot delay it), and that
thread runs the stop on a thread of its own, which waits for such a lock like any other thread would.
A second stop signal while stopping exits at once (roslaunch's SIGTERM after its SIGINT, a second Ctrl-C).
"""
from __future__ import annotations

import os
import signal
import threading
from typing import Callable, Optional, Sequence

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopSignals:
    """Install from the main thread (Python's rule for signal handlers), before anything slow.

    It takes the process's one wakeup fd (`signal.set_wakeup_fd`): nothing else in a node may.
    """

    def __init__(self, on_stop: Callable[[int], None], signals: Sequence[int] = STOP_SIGNALS,
                 hard_exit: Callable[[int], None] = os._exit) -> None:
        self.received: Optional[int] = None      # the first stop signal's number
        self.done = threading.Event()            # on_stop has returned
        self._on_stop = on_stop
        self._hard_exit = hard_exit
        self._signals = frozenset(int(s) for s in signals)
        self._read, write = os.pipe()
        os.set_blocking(write, False)
        for s in signals:
            signal.signal(s, _wake_only)
        signal.set_wakeup_fd(write, warn_on_full_buffer=False)
        threading.Thread(target=self._watch, name="stop_signals_watch", daemon=True).start()

    def _watch(self) -> None:
        while True:
            for signum in os.read(self._read, 64):
                if signum not in self._signals:
                    continue
                if self.received is not None:
                    self._hard_exit(128 + signum)
                    return
                self.received = signum
                threading.Thread(target=self._stop, args=(signum,), name="stop_signals", daemon=True).start()

    def _stop(self, signum: int) -> None:
        try:
            self._on_stop(signum)
        finally:
            self.done.set()


def _wake_only(_signum: int, _frame) -> None:
    """The Python-level handler: the work is done off it (see the module's doc)."""
