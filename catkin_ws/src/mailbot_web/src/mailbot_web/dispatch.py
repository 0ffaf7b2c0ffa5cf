"""What the web app needs of the mail service, as an interface, and its in-process implementation.

The app only asks for a request and a cancel (`Dispatch`); what it shows comes from the `LiveHub`,
fed by whoever hears the service's changes. `CoreDispatch` is the dispatcher's own core
(mailbot_service.dispatch on a real SQLite store) in this process, without ROS: the unit tests and
the bench run the app against it. The ROS node has its own, over the dispatcher's services.
"""
from __future__ import annotations

import threading
import time
from typing import Callable, List, Protocol, Sequence

from mailbot_perception.maps import Map
from mailbot_service.dispatch import Config, Dispatcher, Send
from mailbot_service.model import Priority, ServiceError
from mailbot_service.store import RequestStore
from mailbot_web.hub import LiveHub
from mailbot_web.views import RequestView, request_view

__all__ = ["Dispatch", "CoreDispatch", "ServiceError"]


class Dispatch(Protocol):
    def request(self, sender: str, receiver: str, requester: str, urgent: bool) -> RequestView:
        """The new request; ServiceError (its reason) when refused, TimeoutError when nobody answers."""

    def cancel(self, rid: int, requester: str) -> RequestView:
        """The cancelled request; ServiceError when it cannot be (unknown, finished)."""


class CoreDispatch:
    """The dispatcher's core in this process; every change goes to the hub as the topic would bring it."""

    def __init__(self, store: RequestStore, world: Map, robots: Sequence[str], hub: LiveHub,
                 clock: Callable[[], float] = time.time) -> None:
        self.core = Dispatcher(store, world, robots, Config(), clock())
        self.hub = hub
        self.clock = clock
        self.sent: List[Send] = []      # what would have gone to the robots' inboxes
        self._lock = threading.Lock()   # the core is not thread-safe; the app calls from a pool
        for r in self.core.open.values():
            hub.put_request(request_view(r))
        self._publish()

    def _publish(self) -> None:
        for r in self.core.take_changed():
            self.hub.put_request(request_view(r))

    def request(self, sender: str, receiver: str, requester: str, urgent: bool) -> RequestView:
        with self._lock:
            r, sends = self.core.request(sender, receiver, requester, Priority.URGENT if urgent else Priority.NORMAL,
                                         self.clock())
            self.sent += sends
            self._publish()
        return request_view(r)

    def cancel(self, rid: int, requester: str) -> RequestView:
        with self._lock:
            r, sends = self.core.cancel(rid, requester, self.clock())
            self.sent += sends
            self._publish()
        return request_view(r)

    def robot_event(self, event: Callable[[Dispatcher, float], List[Send]]) -> None:
        """A robot's report, run against the core as the dispatcher node would (tests, bench)."""
        with self._lock:
            self.sent += event(self.core, self.clock())
            self._publish()
