"""Plan priorities: `@label[priority(N)]` orders option, event and intention selection.

Jason selects in file order (options) and FIFO order (events, intentions), so a program's behaviour
depends on the order its plans are written in. A program whose plans carry `priority(N)` on their
labels (Jason's syntax: Jason itself still loads it and ignores the annotation) is selected here as
SAVI's later SaviAgentBrain does, by priority:

* option: the applicable plan of highest priority; ties keep file order;
* event: the event whose best relevant plan is highest; ties keep queue order. An external event
  with no relevant plan goes first: Jason drops it at no cost and selects again in the same cycle,
  so it must not wait behind a relevant one;
* intention: the intention whose top plan is highest; ties keep queue order.

A plan without the annotation has priority 0. A program with none is selected exactly as Jason
does: `PlanPriorities.active` is False and the agent never calls the functions below.
"""
from __future__ import annotations

import math
from typing import Dict, Iterable, List, Optional, Sequence

from ..syntax.plans import Plan
from ..syntax.terms import Num, Struct
from .circumstance import Event, Intention
from .plan_library import PlanLibrary
from .unifier import unify

DEFAULT_PRIORITY = 0.0


def label_priority(plan: Plan) -> Optional[float]:
    """N of the plan's `@label[priority(N)]`, or None without one."""
    label = plan.label
    if label is None:
        return None
    for a in label.annots:
        if type(a) is Struct and a.functor == "priority" and len(a.args) == 1 and type(a.args[0]) is Num:
            return float(a.args[0].val)
    return None


class PlanPriorities:
    """The priorities of one plan library, re-read whenever the library changes (tellHow, .add_plan)."""

    def __init__(self, pl: PlanLibrary) -> None:
        self.pl = pl
        self._seen = -1
        self._active = False
        self._prio: Dict[int, float] = {}    # id(plan) -> priority

    @property
    def active(self) -> bool:
        # asked twice a cycle: the library's change counter, not its size (a Python __len__ call)
        if self.pl.version != self._seen:
            self._reload()
        return self._active

    def _reload(self) -> None:
        self._seen = self.pl.version
        self._prio = {}
        self._active = False
        for p in self.pl.plans:
            n = label_priority(p)
            self._active = self._active or n is not None
            self._prio[id(p)] = DEFAULT_PRIORITY if n is None else n

    def of(self, plan: Plan) -> float:
        n = self._prio.get(id(plan))
        if n is None:          # a plan added since the last look at `active`
            self._reload()
            n = self._prio.get(id(plan), DEFAULT_PRIORITY)
        return n

    def ordered(self, plans: Sequence[Plan]) -> List[Plan]:
        """Plans by decreasing priority, file order among equals (sorted is stable)."""
        return sorted(plans, key=lambda p: -self.of(p))

    def event_priority(self, ev: Event) -> float:
        best = -math.inf
        lit = ev.trigger.lit
        for p in self.pl.candidates(ev.trigger):
            n = self.of(p)
            if n > best and unify(p.trigger.lit, lit, {}):
                best = n
        if best == -math.inf:
            if ev.intention is None:
                return math.inf       # dropped for free: see the module's docstring
            return self.intention_priority(ev.intention)
        return best

    def intention_priority(self, i: Intention) -> float:
        top = i.peek()
        return self.of(top.plan) if top is not None else DEFAULT_PRIORITY


def pop_highest(queue, priority) -> object:
    """Remove and return the first item of the deque with the highest `priority(item)`."""
    best_k, best = 0, -math.inf
    for k, item in enumerate(queue):
        n = priority(item)
        if n > best:
            best_k, best = k, n
    item = queue[best_k]
    del queue[best_k]
    return item


def select_event(pp: PlanPriorities, events) -> Optional[Event]:
    return pop_highest(events, pp.event_priority) if events else None


def select_intention(pp: PlanPriorities, intentions) -> Optional[Intention]:
    return pop_highest(intentions, pp.intention_priority) if intentions else None


def priorities_in(plans: Iterable[Plan]) -> Dict[str, float]:
    """label -> priority of the plans that have one (for tools: the mind inspector, lint)."""
    out = {}
    for p in plans:
        n = label_priority(p)
        if n is not None and p.label is not None:
            out[p.label.functor] = n
    return out
