"""The live picture the web app serves (requests, robots, minds) and its fan-out to SSE clients.

Written from any thread (the ROS callbacks, the dispatcher core of the tests); read by the app.
Each change is encoded once as a server-sent event and queued to every client allowed to see it:
a request to the operators and its requester, robots to everyone, a mind to the operators. A client
that does not keep up (its queue full) is dropped: it reconnects and reloads, never blocks the rest.
"""
from __future__ import annotations

import asyncio
import json
import threading
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Set

from mailbot_web.late import LATE_AFTER_S, late_reason
from mailbot_web.users import User
from mailbot_web.views import RequestView, RobotView

QUEUE_SIZE = 2000
EVERYONE, OPERATORS = "*", "@operators"


@dataclass(eq=False)
class Client:
    user: User
    loop: asyncio.AbstractEventLoop
    queue: asyncio.Queue = field(default_factory=lambda: asyncio.Queue(QUEUE_SIZE))
    dropped: bool = False

    def sees(self, audience: str) -> bool:
        return audience == EVERYONE or self.user.operator or audience == self.user.name


def sse(kind: str, data) -> str:
    return f"event: {kind}\ndata: {json.dumps(data, separators=(',', ':'))}\n\n"


class LiveHub:
    def __init__(self, robots: List[str]) -> None:
        self._lock = threading.Lock()
        self.requests: Dict[int, RequestView] = {}
        self.robots: Dict[str, RobotView] = {name: RobotView(name) for name in robots}
        self.minds: Dict[str, str] = {}
        self._dirty: Set[str] = set()
        self._clients: Set[Client] = set()
        self.sent = 0   # events queued, for the bench

    # -- the app's side ---------------------------------------------------------------------------
    def connect(self, user: User, loop: asyncio.AbstractEventLoop) -> Client:
        client = Client(user, loop)
        with self._lock:
            self._clients.add(client)
        return client

    def disconnect(self, client: Client) -> None:
        with self._lock:
            self._clients.discard(client)

    @property
    def clients(self) -> int:
        with self._lock:
            return len(self._clients)

    def requests_for(self, user: User) -> List[RequestView]:
        with self._lock:
            views = sorted(self.requests.values(), key=lambda r: r.id)
        return [r for r in views if user.operator or r.requester == user.name]

    def request(self, rid: int) -> Optional[RequestView]:
        with self._lock:
            return self.requests.get(rid)

    def robot_list(self) -> List[RobotView]:
        with self._lock:
            return [self.robots[n] for n in sorted(self.robots)]

    # -- the writers' side ------------------------------------------------------------------------
    def put_request(self, view: RequestView) -> None:
        """A request as it is now; its history grows by each change seen (the topic has the last reason only)."""
        with self._lock:
            old = self.requests.get(view.id)
            if not view.history:
                view.history = list(old.history) if old else []
                entry = {"state": view.state, "reason": view.reason, "at": view.updated}
                if not view.history or (view.history[-1]["state"], view.history[-1]["reason"]) != (view.state, view.reason):
                    view.history.append(entry)
            if old is not None:
                if old.updated > view.updated:
                    return      # an older answer than what the topic already brought
                view.note = view.note or old.note
                view.late = view.late or old.late    # until check_late judges the new estimates
                if (old.state, old.reason, old.updated, old.robot) == (view.state, view.reason, view.updated, view.robot):
                    return
            self.requests[view.id] = view
        self._broadcast("request", view.json(), view.requester)

    def put_note(self, rid: int, note: str) -> None:
        with self._lock:
            view = self.requests.get(rid)
            if view is None or view.note == note:
                return
            view.note = note
            data = view.json()
        self._broadcast("request", data, view.requester)

    def check_late(self, now: float, grace_s: float = LATE_AFTER_S) -> List[int]:
        """Mark the requests that became late (or are on time again) and tell their audience; the ids
        that became late."""
        became, changed = [], []
        with self._lock:
            for view in self.requests.values():
                reason = late_reason(view, now, grace_s)
                if reason != view.late:
                    if reason and not view.late:
                        became.append(view.id)
                    view.late = reason
                    changed.append((view.json(), view.requester))
        for data, requester in changed:
            self._broadcast("request", data, requester)
        return became

    def put_robot(self, name: str, **fields) -> None:
        """Robot fields changed; sent to the clients by the next `flush_robots`, so a 30 Hz odometry
        costs the clients no more than the flush rate."""
        with self._lock:
            robot = self.robots.setdefault(name, RobotView(name))
            for k, v in fields.items():
                setattr(robot, k, v)
            self._dirty.add(name)

    def flush_robots(self) -> int:
        with self._lock:
            changed = [self.robots[n].json() for n in sorted(self._dirty)]
            self._dirty.clear()
        if changed:
            self._broadcast("robots", changed, EVERYONE)
        return len(changed)

    def put_mind(self, name: str, text: str) -> None:
        with self._lock:
            if self.minds.get(name) == text:
                return
            self.minds[name] = text
        self._broadcast("mind", {"robot": name, "text": text}, OPERATORS)

    def _broadcast(self, kind: str, data, audience: str) -> None:
        event = sse(kind, data)
        with self._lock:
            clients = [c for c in self._clients if c.sees(audience) and not c.dropped]
        for c in clients:
            try:
                c.loop.call_soon_threadsafe(self._enqueue, c, event)
            except RuntimeError:     # its loop is closed: the server stopped
                c.dropped = True
        self.sent += len(clients)

    @staticmethod
    def _enqueue(client: Client, event: str) -> None:
        try:
            client.queue.put_nowait(event)
        except asyncio.QueueFull:
            client.dropped = True
