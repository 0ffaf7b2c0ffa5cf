"""SIGINT and SIGTERM as a request to stop, carried out on a thread of its own, never inside the handler.

rospy's own handler runs the whole shutdown (unregistering from the master, closing every connection)
inside the signal handler, that is on the main thread, between two bytecodes of whatever it was doing.
A node whose main thread publishes (the simulator's clock loop, the driver's odometry, the reasoner's
actions) can be interrupted while it holds one of rospy's locks, such as a connection queue's, which is
not reentrant: the shutdown then waits for a lock its own thread holds, and the node never exits.
Here the handler only writes the signal's number to a pipe; a daemon thread reads it and runs the stop,
which waits for such a lock like any other thread would. A second signal while stopping exits at once
(roslaunch's SIGTERM after its SIGINT, a second Ctrl-C).
"""
from __future__ import annotations

import os
import signal
import threading
from typing import Callable, Optional, Sequence

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopSignals:
    """Install from the main thread (Python's rule for signal handlers), before anything slow."""

    def __init__(self, on_stop: Callable[[int], None], signals: Sequence[int] = STOP_SIGNALS,
                 hard_exit: Callable[[int], None] = os._exit) -> None:
        self.received: Optional[int] = None      # the first stop signal's number
        self.done = threading.Event()            # on_stop has returned
        self._on_stop = on_stop
        self._hard_exit = hard_exit
        self._read, self._write = os.pipe()
        os.set_blocking(self._write, False)
        for s in signals:
            signal.signal(s, self._handle)
        threading.Thread(target=self._watch, name="stop_signals", daemon=True).start()

    def _handle(self, signum: int, _frame) -> None:
        if self.received is not None:
            self._hard_exit(128 + signum)
            return
        self.received = signum
        try:
            os.write(self._write, bytes([signum]))
        except OSError:   # the pipe is full or closed: a stop is under way already
            pass

    def _watch(self) -> None:
        signum = os.read(self._read, 1)[0]
        try:
            self._on_stop(signum)
        finally:
            self.done.set()
