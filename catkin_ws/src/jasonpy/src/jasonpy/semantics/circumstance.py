"""Events, intended means, intentions, pending actions and the circumstance C (E, I, PA, PI, MB)."""
from __future__ import annotations

import itertools
from collections import deque
from typing import Dict, List, Optional

from ..syntax.plans import Plan, Trigger
from ..syntax.terms import Term


class Event:
    __slots__ = ("trigger", "intention", "option")

    def __init__(self, trigger: Trigger, intention: Optional["Intention"] = None) -> None:
        self.trigger = trigger
        self.intention = intention   # None: external event
        self.option = None

    @property
    def is_external(self) -> bool:
        return self.intention is None

    @property
    def is_atomic(self) -> bool:
        return self.intention is not None and self.intention.atomic_count > 0

    def __repr__(self) -> str:
        return f"{self.trigger}" + ("" if self.intention is None else f" (intention {self.intention.id})")


class Option:
    __slots__ = ("plan", "unif")

    def __init__(self, plan: Plan, unif: dict) -> None:
        self.plan = plan
        self.unif = unif

    def __repr__(self) -> str:
        return f"Option({self.plan.label}, {self.unif})"


class IntendedMeans:
    """A plan instance on an intention's stack; `steps` holds the remaining body, current step last."""
    __slots__ = ("plan", "unif", "trigger", "steps")

    def __init__(self, opt: Option, trigger: Trigger) -> None:
        self.plan = opt.plan
        self.unif = opt.unif
        self.trigger = trigger
        body = opt.plan.body
        self.steps = list(reversed(body)) if len(body) > 1 else list(body)

    def current(self):
        return self.steps[-1] if self.steps else None

    def is_finished(self) -> bool:
        return not self.steps

    def remove_current(self) -> None:
        if self.steps:
            self.steps.pop()

    def insert_next(self, body) -> None:
        """Insert steps to run right after the current one."""
        if not body:
            return
        pos = len(self.steps) - 1 if self.steps else 0
        self.steps[pos:pos] = reversed(body)

    def __repr__(self) -> str:
        rest = "; ".join(str(s) for s in reversed(self.steps))
        return f"{self.trigger} <- ... {rest} / {self.unif}"


_ids = itertools.count(1)


class Intention:
    __slots__ = ("id", "stack", "atomic_count", "suspended", "suspended_ia", "wait_reason")

    def __init__(self, id: Optional[int] = None) -> None:
        # ids count per agent (Circumstance.new_intention), as Jason's do per run: 1, 2, ...
        self.id = next(_ids) if id is None else id
        self.stack: List[IntendedMeans] = []
        self.atomic_count = 0
        self.suspended = False
        # suspended by .suspend while it waited (in PI): it stays suspended when the wait ends
        self.suspended_ia = False
        self.wait_reason = None  # what a goal meta event says it waits for

    def push(self, im: IntendedMeans) -> None:
        self.stack.append(im)
        if im.plan.atomic:
            self.atomic_count += 1

    def pop(self) -> IntendedMeans:
        im = self.stack.pop()
        if im.plan.atomic:
            self.atomic_count -= 1
        return im

    def peek(self) -> Optional[IntendedMeans]:
        return self.stack[-1] if self.stack else None

    def is_finished(self) -> bool:
        return not self.stack

    @property
    def is_atomic(self) -> bool:
        return self.atomic_count > 0

    def __iter__(self):
        return reversed(self.stack)

    def __len__(self) -> int:
        return len(self.stack)

    def __repr__(self) -> str:
        lines = [f"intention {self.id}:"]
        for im in reversed(self.stack):
            lines.append(f"    {im.trigger} <- ... " + "; ".join(str(s) for s in reversed(im.steps)))
        return "\n".join(lines)


class ActionExec:
    """An environment action waiting for its feedback (`Agent.action_feedback`)."""
    __slots__ = ("term", "intention", "result", "reason")

    def __init__(self, term: Term, intention: Intention) -> None:
        self.term = term
        self.intention = intention
        self.result: Optional[bool] = None
        self.reason = None

    def __repr__(self) -> str:
        return str(self.term)


class Circumstance:
    def __init__(self) -> None:
        self.E: deque = deque()
        self.AE: Optional[Event] = None
        self.I: deque = deque()
        self.AI: Optional[Intention] = None
        self.PA: Dict[int, ActionExec] = {}
        self.FA: List[ActionExec] = []
        self.PI: Dict[str, Intention] = {}
        self.PE: Dict[str, Event] = {}
        self.MB: deque = deque()
        self.A: Optional[ActionExec] = None
        self.SE: Optional[Event] = None
        self.SI: Optional[Intention] = None
        self._intention_ids = itertools.count(1)
        # the agent's goal_states.GoalStates when its plans have meta events (^!g), else None
        self.goals = None

    def new_intention(self) -> Intention:
        return Intention(next(self._intention_ids))

    def add_event(self, ev: Event) -> None:
        if ev.intention is not None and ev.intention.atomic_count > 0:
            self.AE = ev
        else:
            self.E.append(ev)

    def watch_goals(self, goals) -> None:
        """Goal meta events from now on: add_event also notes every new goal as pending."""
        self.goals = goals
        plain = self.add_event

        def add_event(ev: Event) -> None:
            plain(ev)
            if ev.trigger.op == "+" and ev.trigger.kind:
                goals.changed(ev.trigger.lit, "!", "pending")
        self.add_event = add_event  # only this agent's, and only once it has ^ plans

    def insert_meta_event(self, ev: Event) -> None:
        """At the front of E, after the meta events already there (Jason's insertMetaEvent)."""
        pos = 0
        for e in self.E:
            if e.trigger.op != "^":
                break
            pos += 1
        self.E.insert(pos, ev)

    def add_running(self, i: Intention) -> None:
        if i.atomic_count > 0:
            self.AI = i
        else:
            self.I.append(i)

    def drop_running(self, i: Intention) -> bool:
        if self.AI is i:
            self.AI = None
            return True
        try:
            self.I.remove(i)
            return True
        except ValueError:
            return False

    def all_intentions(self):
        """Every intention anywhere (running, atomic, in events, pending)."""
        seen = []
        for i in list(self.I):
            seen.append(i)
        if self.AI is not None:
            seen.append(self.AI)
        if self.SI is not None and self.SI not in seen:
            seen.append(self.SI)
        for e in list(self.E) + ([self.AE] if self.AE else []):
            if e.intention is not None and e.intention not in seen:
                seen.append(e.intention)
        for a in self.PA.values():
            if a.intention not in seen:
                seen.append(a.intention)
        for i in self.PI.values():
            if i not in seen:
                seen.append(i)
        for e in self.PE.values():
            if e.intention is not None and e.intention not in seen:
                seen.append(e.intention)
        return seen
