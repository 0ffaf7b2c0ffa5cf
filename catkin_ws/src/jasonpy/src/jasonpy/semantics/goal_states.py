"""Goal meta events `^!g[state(S)[reason(R)]]` (Jason 3.3's GoalListenerForMetaEvents).

Each change of a goal's state is noted when it happens and becomes an event at the beginning of
the next deliberation, placed before every other event but after earlier meta events, and only
when some plan is relevant for it. Nothing of this runs for a program without `^` plans.
"""
from __future__ import annotations

from typing import List, Optional, Tuple

from ..syntax.plans import Trigger
from ..syntax.terms import Str, Struct, Term
from .circumstance import Event

# what a failure's reason is, by the error it annotates (Jason passes it at each call site)
_FAIL_REASONS = {"action_failed", "ask_failed", "constraint_failed", "test_goal_failed",
                 "belief_revision_failed", "wait_timeout"}
_EMPTY = Str("")


def failure_reason(annots) -> Optional[Term]:
    for a in annots or ():
        if type(a) is Struct and a.functor == "error" and len(a.args) == 1:
            e = a.args[0]
            name = e.functor if type(e) is Struct else str(e)
            if name in _FAIL_REASONS:
                return Struct(name)
            if name.startswith("body_var_") or name == "unknown":
                return None
            return Struct("ia_failed")
    return None


class GoalStates:
    def __init__(self, agent) -> None:
        self.agent = agent
        self.pending: List[Tuple[Term, str, str, Optional[Term]]] = []

    def changed(self, lit: Term, kind: str, state: str, reason: Optional[Term] = None) -> None:
        self.pending.append((lit, kind, state, reason))

    def finished(self, trigger: Trigger, result: Optional[str]) -> None:
        if result is not None:
            self.changed(trigger.lit, trigger.kind, result)
        self.changed(trigger.lit, trigger.kind, "finished")

    def failed(self, i, im, reason: Optional[Term], relevant: bool) -> None:
        """generateGoalDeletion's listeners: i's top goal failed; without a -!g plan all of i ends."""
        t = im.trigger
        self.changed(t.lit, t.kind, "failed", reason)
        if relevant:
            self.changed(t.lit, t.kind, "executing", Struct("has_failure_plan"))
            return
        self.finished(t, None)
        if i is not None:
            for other in reversed(i.stack):
                if other is not im:
                    self.finished(other.trigger, "failed")

    def no_plan(self, t: Trigger, kind: str, relevant: bool, i) -> None:
        """generateGoalDeletionFromEvent's listeners: no relevant/applicable plan for goal t."""
        self.changed(t.lit, t.kind, "failed", Struct(f"no_{kind}_plan"))
        if relevant:
            self.changed(t.lit, t.kind, "executing", Struct("has_failure_plan"))
            return
        self.finished(t, None)
        if i is not None:
            for im in reversed(i.stack):
                self.finished(im.trigger, "failed")

    def dropped(self, i) -> None:
        """Jason's intentionDropped: every goal of i ends, dropped."""
        for im in reversed(i.stack):
            t = im.trigger
            if t.op == "+" and t.kind:
                self.finished(t, "dropped")

    def top(self, i, state: str, reason: Optional[Term] = None) -> None:
        """intentionWaiting / intentionResumed / intentionExecuting: about i's top goal only."""
        im = i.peek()
        if im is not None and im.trigger.op == "+" and im.trigger.kind:
            self.changed(im.trigger.lit, im.trigger.kind, state, reason)

    def flush(self) -> None:
        """Run at the beginning of deliberation: the noted changes become meta events."""
        if not self.pending:
            return
        todo, self.pending = self.pending, []
        C, pl = self.agent.C, self.agent.pl
        for lit, kind, state, reason in todo:
            if type(lit) is not Struct:
                continue
            st = Struct("state", (Struct(state),), (Struct("reason", (reason if reason is not None else _EMPTY,)),))
            t = Trigger("^", kind, lit.add_annots([st]))
            if pl.has_candidate(t):
                C.insert_meta_event(Event(t, None))
