"""What the web app shows of a request and a robot, as plain values (JSON as they are).

`request_view` takes anything with a request's fields (a `mailbot_service.model.Request` or a
`RequestState` message), as mailbot_service.present does, so the app reads the same from either.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import List, Optional

FINISHED = ("delivered", "failed", "cancelled")


def _value(x):
    return getattr(x, "value", x)


@dataclass
class RequestView:
    id: int
    sender: str
    receiver: str
    requester: str
    priority: str
    created: float
    updated: float
    state: str
    robot: str
    attempts: int
    eta_pickup: float       # 0: unknown
    eta_delivery: float
    returning: bool
    reason: str
    note: str = ""
    late: str = ""          # why it is late (mailbot_web.late), "" while on time
    history: List[dict] = field(default_factory=list)   # {state, reason, at}, oldest first

    @property
    def finished(self) -> bool:
        return self.state in FINISHED

    def json(self) -> dict:
        return asdict(self)


def request_view(r, note: str = "") -> RequestView:
    history = [{"state": _value(t.state), "reason": t.reason, "at": t.at} for t in getattr(r, "history", ()) or ()]
    reason = getattr(r, "reason", None)
    if reason is None:
        reason = history[-1]["reason"] if history else ""
    return RequestView(id=int(r.id), sender=r.sender, receiver=r.receiver, requester=r.requester,
                       priority=_value(r.priority), created=float(r.created), updated=float(r.updated),
                       state=_value(r.state), robot=r.robot or "", attempts=int(r.attempts),
                       eta_pickup=float(r.eta_pickup or 0.0), eta_delivery=float(r.eta_delivery or 0.0),
                       returning=bool(r.returning), reason=reason, note=note, history=history)


@dataclass
class RobotView:
    name: str
    x: Optional[float] = None     # map frame, m; None until its pose is known
    y: Optional[float] = None
    yaw: float = 0.0
    stamp: float = 0.0            # the pose's time on the graph's clock (sim time on the simulator)
    battery: Optional[float] = None   # charge ratio
    post: str = ""                # the last post it saw
    state: str = ""               # its last progress line (mailbot_agent.progress)
    seen: float = 0.0             # wall time of its last message

    def json(self) -> dict:
        return asdict(self)
