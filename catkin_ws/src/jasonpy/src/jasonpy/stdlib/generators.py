"""Internal actions that enumerate solutions by counting: .range."""
from __future__ import annotations

from ..semantics.reasoning_cycle import IAError
from ..semantics.unifier import unify
from ..syntax.terms import Num, Var
from . import internal_action


def _int(t, what: str) -> int:
    if type(t) is not Num:
        raise IAError(f".range: {what} {t} is not a number", "wrong_arguments")
    return int(t.val)


@internal_action(".range")
def range_(ag, args, u):
    """`.range(X, Start, End[, Step])`: X = Start, Start+Step, ... up to End; a number is tested."""
    if len(args) not in (3, 4):
        raise IAError(".range needs 3 or 4 arguments", "wrong_arguments")
    start, end = _int(args[1], "start"), _int(args[2], "end")
    step = _int(args[3], "step") if len(args) == 4 else 1
    if type(args[0]) is not Var:
        v = _int(args[0], "value")
        return start <= v <= end
    return _count(args[0], start, end, step, u)


def _count(var, start: int, end: int, step: int, u):
    v = start
    # Jason's iterator: a step of 0 never ends, as it does in Jason; refuse it instead
    if step == 0:
        raise IAError(".range: the step is 0", "wrong_arguments")
    while (v <= end) if step > 0 else (v >= end):
        u2 = dict(u)
        unify(var, Num(v), u2)
        yield u2
        v += step
