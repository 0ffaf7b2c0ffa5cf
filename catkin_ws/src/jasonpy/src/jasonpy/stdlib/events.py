"""Event and goal-state internal actions: .drop_event .signal .suspended .done .drop_future_intention .at."""
from __future__ import annotations

from ..semantics.circumstance import Event
from ..semantics.reasoning_cycle import IAError
from ..semantics.unifier import capply, unify
from ..syntax.plans import ACHIEVE, ACHIEVE_NF, Trigger
from ..syntax.terms import SOURCE_SELF, Str, Struct, Var
from . import internal_action
from .intentions import _drop_intention, _goal_matches, _im_goal, drop_desire, succeed_goal
from .plans import _trigger_of


@internal_action(".drop_event")
def drop_event(ag, args, u):
    """Takes the events `+!G` out of E (and PE); intentions are left alone."""
    C = ag.C
    C.E = type(C.E)(e for e in C.E if not _is_goal_event(e, args[0]))
    return True


def _is_goal_event(e, pat) -> bool:
    t = e.trigger
    return t.kind == "!" and t.op == "+" and _goal_matches(pat, t.lit)


@internal_action(".signal")
def signal(ag, args, u):
    """`.signal({+e})`: a new external event, as if perceived (source(self) unless given)."""
    trig = _trigger_of(args[0])
    lit = capply(trig.lit, u)  # `{+CA}`: a plan term keeps its variables until used
    if type(lit) is Struct and len(args) == 2 and args[1] == Struct("type_signal"):
        lit = lit.add_annots((Struct("signal"),))
    if type(lit) is Struct and not lit.has_source():
        lit = lit.add_annots((SOURCE_SELF,))
    ag.C.add_event(Event(Trigger(trig.op, trig.kind, lit)))
    return True


@internal_action(".suspended")
def suspended(ag, args, u):
    """`.suspended(G, R)`: G is a goal of an intention waiting for an action (R = act) or parked."""
    C = ag.C
    for a in C.PA.values():
        if _has_goal(a.intention, args[0]):
            return unify(args[1], Struct("act"), u)
    for key, i in C.PI.items():
        if _has_goal(i, args[0]):
            return unify(args[1], Str(key), u)
    return False


def _has_goal(i, pat) -> bool:
    return any(_im_goal(im) is not None and _goal_matches(pat, _im_goal(im)) for im in i)


@internal_action(".done")
def done(ag, args, u):
    """`.done(G)`: G achieved (as .succeed_goal); `.done` alone: the goal of the running plan."""
    if args:
        return succeed_goal(ag, args, u)
    i = ag.C.SI
    if i is None or i.peek() is None:
        return True
    return succeed_goal(ag, (i.peek().trigger.lit,), u)


@internal_action(".drop_future_intention")
def drop_future_intention(ag, args, u):
    """Drops the desires G and every intention whose running plan still has `!G` ahead of it."""
    C = ag.C
    pat = args[0]
    for i in list(C.all_intentions()):
        im = i.peek()
        if im is not None and any(st.kind in (ACHIEVE, ACHIEVE_NF) and type(st.term) is not Var
                                  and unify(st.term, pat, dict(im.unif)) for st in im.steps):
            if i is C.SI:
                i.stack.clear()
            else:
                _drop_intention(ag, i)
    C.E = type(C.E)(e for e in C.E if not _is_goal_event(e, pat))
    return True


_ = drop_desire


_AT_UNITS = (("s", 1000), ("second", 1000), ("m", 60000), ("minute", 60000), ("h", 3600000),
             ("hour", 3600000), ("d", 86400000), ("day", 86400000))


def _at_delay_ms(text: str) -> int:
    """Jason's `.at` times: "now +N" (ms) or "now +N unit" (s/second, m/minute, h/hour, d/day)."""
    t = text.strip()
    if not t.startswith("now"):
        raise IAError(f"the time parameter ('{text}') of .at is not implemented", "wrong_arguments")
    t = t[3:].strip()
    if not t.startswith("+"):
        raise IAError(f"the time parameter ('{text}') of .at did not parse", "wrong_arguments")
    number, _, unit = t[1:].strip().partition(" ")
    try:
        n = int(number)
    except ValueError:
        raise IAError(f"the time parameter ('{text}') of .at did not parse", "wrong_arguments")
    unit = unit.strip()
    for name, ms in _AT_UNITS:
        if unit == name or (len(name) > 1 and unit.startswith(name)):
            return n * ms
    return n


@internal_action(".at")
def at(ag, args, u):
    """`.at("now +2 s", {+!g})`: the event is added when the time comes (a timer of the agent's
    clock, checked each cycle; `.drop_all_intentions` cancels it, as in Jason)."""
    if len(args) != 2 or type(args[0]) is not Str:
        raise IAError(".at needs a time string and an event", "wrong_arguments")
    delay = _at_delay_ms(args[0].val)
    trig = _trigger_of(args[1])
    lit = capply(trig.lit, u)
    if type(lit) is Struct and not lit.has_source():
        lit = lit.add_annots((SOURCE_SELF,))
    event = Trigger(trig.op, trig.kind, lit)
    ag.timers.append((ag.clock() + delay / 1000.0, f"at-{id(event)}",
                      lambda key: ag.C.add_event(Event(event))))
    return True
