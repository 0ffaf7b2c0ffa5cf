"""A mail request, its states and the state changes it may go through (the issue's list, nothing more).

A request is a value: every change makes a new `Request` with one more `Transition` in its history,
so what the store wrote and what the dispatcher acts on are the same object.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass, field, replace
from typing import Dict, FrozenSet, Optional, Tuple


class ServiceError(ValueError):
    """Bad input to the service (unknown post, unknown request, a cancel of a finished one...): nothing changed."""


class State(str, enum.Enum):
    QUEUED = "queued"
    ASSIGNED = "assigned"
    COLLECTING = "collecting"
    CARRYING = "carrying"
    DELIVERED = "delivered"
    FAILED = "failed"
    CANCELLED = "cancelled"


class Priority(str, enum.Enum):
    NORMAL = "normal"
    URGENT = "urgent"


TERMINAL: FrozenSet[State] = frozenset({State.DELIVERED, State.FAILED, State.CANCELLED})
# A robot holds the request in these states (and the dispatcher must not give the robot another).
WITH_ROBOT: FrozenSet[State] = frozenset({State.ASSIGNED, State.COLLECTING, State.CARRYING})

# Which state may follow which. CARRYING -> CARRYING is the mail going back after a late cancel,
# or the robot re-sent its mission; CARRYING never goes back to QUEUED: the mail is on that robot.
ALLOWED: Dict[State, FrozenSet[State]] = {
    State.QUEUED: frozenset({State.ASSIGNED, State.CANCELLED, State.FAILED}),
    State.ASSIGNED: frozenset({State.ASSIGNED, State.COLLECTING, State.CARRYING, State.QUEUED, State.CANCELLED,
                               State.FAILED, State.DELIVERED}),
    State.COLLECTING: frozenset({State.COLLECTING, State.CARRYING, State.QUEUED, State.CANCELLED, State.FAILED,
                                 State.DELIVERED}),
    State.CARRYING: frozenset({State.CARRYING, State.DELIVERED, State.CANCELLED, State.FAILED}),
    State.DELIVERED: frozenset(),
    State.FAILED: frozenset(),
    State.CANCELLED: frozenset(),
}

MAX_ATTEMPTS = 3


@dataclass(frozen=True)
class Transition:
    """One entry of a request's history: the state it entered, when, why, and with which robot."""
    at: float
    state: State
    reason: str
    robot: Optional[str] = None


@dataclass(frozen=True)
class Request:
    id: int
    sender: str
    receiver: str
    requester: str
    priority: Priority
    created: float
    updated: float
    state: State
    robot: Optional[str] = None
    attempts: int = 0
    eta_pickup: Optional[float] = None
    eta_delivery: Optional[float] = None
    # True once a cancel arrived after the pick-up: the robot is taking the mail back to the sender,
    # and the request ends `cancelled` when it is there (the one field beyond the list).
    returning: bool = False
    history: Tuple[Transition, ...] = field(default=(), compare=False)

    @property
    def finished(self) -> bool:
        return self.state in TERMINAL

    @property
    def destination(self) -> str:
        """Where the mail goes now: the receiver, or back to the sender after a late cancel."""
        return self.sender if self.returning else self.receiver

    def queue_key(self) -> Tuple[int, float, int]:
        """Urgent first, then oldest (ties by id, which grows with creation)."""
        return (0 if self.priority is Priority.URGENT else 1, self.created, self.id)

    def moved(self, state: State, reason: str, at: float, **changes) -> "Request":
        """This request in `state`; ValueError for a change the state machine does not allow."""
        if state not in ALLOWED[self.state]:
            raise ValueError(f"request {self.id}: {self.state.value} -> {state.value} is not a valid change ({reason})")
        robot = changes.get("robot", self.robot)
        entry = Transition(at, state, reason, robot)
        return replace(self, state=state, updated=at, history=self.history + (entry,), **changes)


def parse_priority(text: str) -> Priority:
    try:
        return Priority(text)
    except ValueError:
        raise ServiceError(f"priority must be one of {', '.join(p.value for p in Priority)}, not {text!r}") from None


def parse_states(names) -> Tuple[State, ...]:
    out = []
    for name in names:
        try:
            out.append(State(name))
        except ValueError:
            raise ServiceError(f"unknown state {name!r}; states: {', '.join(s.value for s in State)}") from None
    return tuple(out)
