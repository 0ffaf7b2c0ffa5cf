"""`.foreach`, `.loop`, `.if_then_else`: the internal actions that Jason's `for`, `while` and `if`
are, when a program calls them by name; they run as those statements do, in the same cycle."""
from __future__ import annotations

from ..semantics.reasoning_cycle import IAError, SuspendIntention
from ..syntax.plans import FOR, IF, WHILE, BodyStep
from ..syntax.terms import PlanTerm
from . import internal_action


def _body(t, name: str):
    if not isinstance(t, PlanTerm) or t.body is None:
        raise IAError(f"{name}: {t} is not a plan body {{ ... }}", "wrong_arguments")
    return list(t.body)


def _run_as(ag, step: BodyStep):
    """Put the statement in the call's place and run it now, as the step it stands for."""
    i = ag.C.SI
    im = i.peek()
    im.steps[-1] = step
    if ag.exec_int(i):
        ag.clr_int(i)
    raise SuspendIntention()


@internal_action(".foreach")
def foreach(ag, args, u):
    if len(args) != 2:
        raise IAError(".foreach needs a condition and a body", "wrong_arguments")
    return _run_as(ag, BodyStep(FOR, args[0], (_body(args[1], ".foreach"),), ag.C.SI.peek().current().line))


@internal_action(".loop")
def loop(ag, args, u):
    if len(args) != 2:
        raise IAError(".loop needs a condition and a body", "wrong_arguments")
    return _run_as(ag, BodyStep(WHILE, args[0], (_body(args[1], ".loop"),), ag.C.SI.peek().current().line))


@internal_action(".if_then_else")
def if_then_else(ag, args, u):
    if len(args) not in (2, 3):
        raise IAError(".if_then_else needs a condition, a body and maybe an else body", "wrong_arguments")
    els = _body(args[2], ".if_then_else") if len(args) == 3 else None
    return _run_as(ag, BodyStep(IF, args[0], (_body(args[1], ".if_then_else"), els),
                                ag.C.SI.peek().current().line))
