"""`.intention(Id, State[, Stack[, current]])` and `.current_intention(I)`: intentions as terms."""
from __future__ import annotations

from pathlib import Path

from ..semantics.unifier import rename_vars, unify
from ..syntax.terms import Num, PlanTerm, Str, Struct, Var, make_list
from . import internal_action


def _im_term(ag, im) -> Struct:
    """Jason's IntendedMeans.getAsTerm: im(Label[code_line,code_src], {Trigger}, {Body}, Unifier)."""
    p = im.plan
    src = Str(Path(ag.source_file).name) if p.source != "kqml" else Str("kqmlPlans.asl")
    label = p.label.add_annots((Struct("code_line", (Num(p.src_line),)), Struct("code_src", (src,))))
    trig = PlanTerm(trigger=im.trigger)
    body = rename_vars(PlanTerm(body=tuple(reversed(im.steps))), {})
    unif = make_list([Struct("map", (Var(f"_{k}"), v)) for k, v in im.unif.items()])
    return Struct("im", (label, trig, body, unif))


def _stack(ag, i) -> Struct:
    return make_list([_im_term(ag, im) for im in i])


def _state(C, i) -> Struct:
    """Jason's getStateBasedOnPlace: running, waiting (an action, a reply, .wait), suspended."""
    if i.id in C.PA and C.PA[i.id].intention is i:
        return Struct("waiting", (), (Struct("action", (C.PA[i.id].term,)),))
    for key, pi in C.PI.items():
        if pi is i:
            if key.startswith("suspended-"):
                return Struct("suspended")
            return Struct("waiting")
    return Struct("running")


def _current(C):
    i = C.SI
    if i is None and C.SE is not None:
        i = C.SE.intention
    return i


@internal_action(".intention")
def intention(ag, args, u):
    C = ag.C
    if len(args) == 4 and str(args[3]) == "current":
        i = _current(C)
        if i is None:
            return False
        u2 = dict(u)
        ok = (unify(args[0], Num(i.id), u2) and unify(args[1], Struct("running"), u2)
              and unify(args[2], _stack(ag, i), u2))
        if ok:
            u.clear()
            u.update(u2)
        return ok
    return _each_intention(ag, args, u)


def _each_intention(ag, args, u):
    C = ag.C
    for i in sorted(C.all_intentions(), key=lambda x: x.id):
        if not i.stack:
            continue
        u2 = dict(u)
        if unify(args[0], Num(i.id), u2) and unify(args[1], _state(C, i), u2) and (
                len(args) < 3 or unify(args[2], _stack(ag, i), u2)):
            yield u2


@internal_action(".current_intention")
def current_intention(ag, args, u):
    i = _current(ag.C)
    return i is not None and unify(Struct("intention", (Num(i.id), _stack(ag, i))), args[0], u)
