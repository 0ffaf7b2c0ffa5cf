"""Group commit for the dispatcher: events run one at a time, their changes are committed together.

Callers (service handlers, topic callbacks) `submit` an event; one thread takes every event that
has queued up, runs each against the dispatcher inside one store batch, commits once, and only
then hands the batch's messages to `deliver` and wakes the callers. A refused event (ServiceError)
raises before it changes anything; what an event wrote before failing otherwise stays written,
as the dispatcher's memory has it (undoing it in the file alone would part the two). Under load, one fsync then covers many state changes; alone, an event
costs one commit, as without batching. Nothing is sent and no caller is answered before its
changes are on disk.
"""
from __future__ import annotations

import threading
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Any, Callable, Deque, List, Optional, Tuple

from .dispatch import Send
from .model import ServiceError
from .store import RequestStore

Event = Callable[[float], Tuple[Any, List[Send]]]


@dataclass
class Job:
    event: Event
    done: threading.Event = field(default_factory=threading.Event)
    result: Any = None
    error: Optional[BaseException] = None

    def wait(self, timeout: Optional[float] = None) -> Any:
        """The event's result once committed; re-raises what it raised (ServiceError: nothing changed)."""
        if not self.done.wait(timeout):
            raise TimeoutError("the dispatcher did not get to it in time")
        if self.error is not None:
            raise self.error
        return self.result


class Batcher:
    def __init__(self, store: RequestStore, deliver: Callable[[List[Send]], None],
                 after: Callable[[], None] = lambda: None, clock: Callable[[], float] = time.time,
                 max_batch: int = 500) -> None:
        self.store, self.deliver, self.after, self.clock = store, deliver, after, clock
        self.max_batch = max_batch
        self._jobs: Deque[Job] = deque()
        self._cv = threading.Condition()
        self.batches = 0          # how many commits so far (the bench's and tests' measure)
        self.events = 0

    def submit(self, event: Event) -> Job:
        job = Job(event)
        with self._cv:
            self._jobs.append(job)
            self._cv.notify()
        return job

    def call(self, event: Event, timeout: Optional[float] = None) -> Any:
        return self.submit(event).wait(timeout)

    def run_once(self, timeout: float) -> int:
        """Run the events queued (waiting up to `timeout` for a first one); how many ran.

        A failed commit (disk full, I/O error) is raised: the dispatcher's memory is then ahead of
        its store, and only a restart, which reloads the store, is safe."""
        with self._cv:
            if not self._jobs:
                self._cv.wait(timeout)
            jobs = [self._jobs.popleft() for _ in range(min(len(self._jobs), self.max_batch))]
        if not jobs:
            return 0
        sends: List[Send] = []
        try:
            with self.store.batch():
                for job in jobs:
                    try:
                        job.result, out = job.event(self.clock())
                        sends += out
                    except (ServiceError, ValueError, KeyError) as err:
                        job.error = err
        except BaseException as err:
            for job in jobs:
                job.error = job.error or err
                job.done.set()
            raise
        self.batches += 1
        self.events += len(jobs)
        self.deliver(sends)
        self.after()
        for job in jobs:
            job.done.set()
        return len(jobs)

    def pending(self) -> int:
        with self._cv:
            return len(self._jobs)

    def wake(self) -> None:
        with self._cv:
            self._cv.notify_all()
