"""How the `mail` CLI shows requests: one line per request, one line per change (no ROS here).

Takes anything with a request's fields (a `model.Request` or a `RequestState` message), so the
lines read the same from the store and from the topic.
"""
from __future__ import annotations

import time

FINISHED = ("delivered", "failed", "cancelled")


def _clock(t: float) -> str:
    return time.strftime("%H:%M:%S", time.localtime(t)) if t else "-"


def _value(x) -> str:
    return getattr(x, "value", x)


def request_line(r) -> str:
    """`#12 post1 -> post4 [urgent] carrying mailbot1 (attempt 1) eta 12:03:04: why`"""
    state = _value(r.state)
    prio = " [urgent]" if _value(r.priority) == "urgent" else ""
    who = f" {r.robot}" if r.robot and state not in ("queued",) else ""
    attempt = f" (attempt {r.attempts})" if r.attempts else ""
    back = " (back to sender)" if r.returning and state == "carrying" else ""
    eta = ""
    if state in ("assigned", "collecting"):
        eta = f" pick-up ~{_clock(r.eta_pickup)}"
    elif state == "carrying":
        eta = f" delivery ~{_clock(r.eta_delivery)}"
    return f"#{r.id} {r.sender} -> {r.receiver}{prio} {state}{who}{attempt}{back}{eta}"


def change_line(r, reason: str, at: float) -> str:
    """A progress line of `mail watch`, stamped like user_interface's: `[12:03:04] #12 post1 -> post4: carrying: why`."""
    return f"[{_clock(at)}] #{r.id} {r.sender} -> {r.receiver}: {_value(r.state)}: {reason}"
