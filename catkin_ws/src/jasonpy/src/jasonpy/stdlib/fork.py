"""`.fork(and|or, {B1}, {B2}, ...)` and its `.join`: one new intention per body, joined again after them."""
from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import List

from ..semantics.circumstance import Intention
from ..semantics.reasoning_cycle import IAError, SuspendIntention
from ..syntax.plans import INTERNAL, BodyStep
from ..syntax.terms import ObjTerm, PlanTerm, Struct
from . import internal_action
from .intentions import _drop_intention


@dataclass
class ForkData:
    is_and: bool
    intentions: List[Intention] = field(default_factory=list)
    to_finish: int = 0


@internal_action(".fork")
def fork(ag, args, u):
    """Jason: the forking intention stops; each branch runs a copy of it (the plans below are
    shared, the top one copied) with its body, then `.join`, then what followed the fork."""
    if len(args) < 2 or str(args[0]) not in ("and", "or"):
        raise IAError(".fork needs and/or and at least one plan body", "wrong_arguments")
    C = ag.C
    cur = C.SI
    top = cur.peek()
    fd = ForkData(str(args[0]) == "and")
    after = top.steps[:-1]  # the steps after the .fork, current-last order
    join = BodyStep(INTERNAL, Struct(".join", (ObjTerm(fd),)), None, top.current().line)
    for body in args[1:]:
        if not isinstance(body, PlanTerm) or body.body is None:
            raise IAError(f".fork: {body} is not a plan body {{ ... }}", "wrong_arguments")
        i = C.new_intention()
        i.atomic_count = cur.atomic_count
        i.stack = list(cur.stack[:-1])
        im = copy.copy(top)
        im.unif = dict(top.unif)
        im.steps = list(after) + [join] + list(reversed(body.body))
        i.stack.append(im)
        fd.intentions.append(i)
        fd.to_finish += 1
        C.add_running(i)
    raise SuspendIntention()


@internal_action(".join")
def join(ag, args, u):
    fd = args[0].obj
    i = ag.C.SI
    fd.to_finish -= 1
    if fd.is_and:
        if fd.to_finish > 0:
            raise SuspendIntention()  # the last branch to arrive goes on, the others end here
        return True
    for other in fd.intentions:
        if other is not i:
            _drop_intention(ag, other)
    return True
