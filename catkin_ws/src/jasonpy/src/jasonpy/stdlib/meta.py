"""Internal actions about terms and the interpreter itself: .type .eval .internal_action .version
.nano_time .set_random_seed .shuffle .puts .print_unifier .list_plans .relevant_plan .perceive .log
.verbose."""
from __future__ import annotations

import random
import re
import time

from ..semantics.logic import first
from ..semantics.reasoning_cycle import IAError
from ..semantics.unifier import capply, each_unifier, is_list, unify
from ..syntax.lexer import AslSyntaxError
from ..syntax.parser import parse_plan, parse_term
from ..syntax.terms import (FALSE, TRUE, Arith, Cons, Log, NIL, Num, PlanTerm, Rel, Str, Struct, Term,
                            Var, make_list)
from . import internal_action

JASON_VERSION = "3.3.2"  # the version whose behaviour jasonpy follows (conformance/)


def _types(t: Term):
    """Jason's .type order: number atom literal string list structure ground free."""
    tt = type(t)
    out = []
    if tt is Num or tt is Arith:
        out.append("number")
    if tt is Struct and not t.args and not t.annots and not t.neg:
        out.append("atom")
    if tt is Struct:
        out.append("literal")
    if tt is Str:
        out.append("string")
    if tt is Cons or t is NIL:
        out.append("list")
    if (tt is Struct and (t.args or t.annots)) or tt is Cons or t is NIL or tt in (Rel, Log):
        out.append("structure")
    if tt is PlanTerm:
        out.append("plan")
    if t.is_ground():
        out.append("ground")
    if tt is Var:
        out.append("free")
    return out


@internal_action(".type")
def type_(ag, args, u):
    types = [Struct(n) for n in _types(args[0])]
    if type(args[1]) is not Var:
        return args[1] in types
    return each_unifier(args[1], types, u)


@internal_action(".eval")
def eval_(ag, args, u):
    return unify(args[0], TRUE if first(args[1], ag, u) is not None else FALSE, u)


@internal_action(".internal_action")
def internal_action_(ag, args, u):
    t = args[0]
    return type(t) is Struct and t.functor.startswith(".")


@internal_action(".version")
def version(ag, args, u):
    return unify(args[0], Str(JASON_VERSION), u)


@internal_action(".nano_time")
def nano_time(ag, args, u):
    return unify(args[0], Num(float(time.perf_counter_ns())), u)


@internal_action(".set_random_seed")
def set_random_seed(ag, args, u):
    if type(args[0]) is not Num:
        raise IAError(".set_random_seed needs a number", "wrong_arguments")
    random.seed(int(args[0].val))
    return True


@internal_action(".shuffle")
def shuffle(ag, args, u):
    if not is_list(args[0]):
        raise IAError(f".shuffle: {args[0]} is not a list", "wrong_arguments")
    from ..syntax.terms import list_items
    items = list_items(args[0])
    random.shuffle(items)
    return unify(args[1], make_list(items), u)


_PUTS_VAR = re.compile(r"#\{[^}]*\}")


@internal_action(".puts")
def puts(ag, args, u):
    """`.puts("X is #{X}")` prints; with a last unbound argument the text is bound to it instead."""
    def value(m):
        name = m.group()[2:-1]
        try:
            t = parse_term(name)
        except AslSyntaxError:
            return m.group()
        if type(t) in (Arith, Rel, Log):  # Jason's parseTerm reads no expression: left as written
            return m.group()
        t = capply(t, u)
        return t.val if type(t) is Str else str(t)
    text = "".join(_PUTS_VAR.sub(value, a.val) for a in args if type(a) is Str)
    if args and type(args[-1]) is Var:
        return unify(Str(text), args[-1], u)
    ag.arch.print_line(text)
    return True


@internal_action(".print_unifier")
def print_unifier(ag, args, u):
    for name, v in u.items():
        ag.arch.print_line(f"{name}={v}")
    ag.arch.print_line("done")
    return True


@internal_action(".list_plans")
def list_plans(ag, args, u):
    for p in ag.pl:
        if p.source != "kqml":
            ag.arch.print_line(str(p))
    return True


@internal_action(".relevant_plan")
def relevant_plan(ag, args, u):
    """`.relevant_plan({+!g}, P)`: each plan whose trigger the event matches, one solution each."""
    from .plans import _trigger_of
    if type(args[0]) is Var and isinstance(args[1], PlanTerm) and args[1].plan is not None:
        return unify(args[0], PlanTerm(trigger=args[1].plan.trigger), u)
    trig = _trigger_of(args[0])
    return _relevant_each(ag, trig, args[1], u)


def _relevant_each(ag, trig, out, u):
    for p in ag.pl.candidates(trig):
        u2 = dict(u)
        if p.trigger.op == trig.op and unify(p.trigger.lit, trig.lit, u2) and \
                unify(out, PlanTerm(plan=p), u2):
            yield u2


@internal_action(".perceive")
def perceive(ag, args, u):
    ag.buf(ag.arch.perceive())
    return True


@internal_action(".log")
def log_(ag, args, u):
    """`.log(Level, Text...)`: printed as .print does, after the level."""
    ag.arch.print_line("".join(a.val if type(a) is Str else str(a) for a in args[1:]))
    return True


@internal_action(".verbose")
def verbose(ag, args, u):
    if type(args[0]) is not Num:
        raise IAError(".verbose needs a level 0, 1 or 2", "wrong_arguments")
    ag.settings.verbose = args[0].val >= 2
    return True


_ = (parse_plan,)
