"""Core internal actions: printing, names, type tests, term conversion, .fail, time, belief helpers."""
from __future__ import annotations

import datetime
import logging
import random
import time

from ..semantics.message import nested_source
from ..semantics.reasoning_cycle import IAError
from ..semantics.unifier import is_list, unify
from ..syntax.lexer import AslSyntaxError
from ..syntax.parser import parse_term
from ..syntax.plans import Plan
from ..syntax.terms import (Cons, NIL, Num, PlanTerm, Str, Struct, Var, list_items, make_list,
                            source)
from . import internal_action

log = logging.getLogger("jasonpy")


def _text(t) -> str:
    return t.val if type(t) is Str else str(t)


@internal_action(".print")
def print_(ag, args, u):
    msg = "".join(_text(a) for a in args)
    ag.arch.print_line(msg)
    return True


@internal_action(".println")
def println(ag, args, u):
    return print_(ag, args, u)


@internal_action(".printf")
def printf(ag, args, u):
    if not args or type(args[0]) is not Str:
        raise IAError(".printf needs a format string", "wrong_arguments")
    fmt = args[0].val
    vals = [a.val if type(a) in (Num, Str) else str(a) for a in args[1:]]
    try:
        ag.arch.print_line(fmt.replace("%n", "\n") % tuple(vals))
    except (TypeError, ValueError) as e:
        raise IAError(f".printf: {e}", "wrong_arguments")
    return True


@internal_action(".my_name")
def my_name(ag, args, u):
    return unify(args[0], Struct(ag.name), u)


@internal_action(".fail")
def fail(ag, args, u):
    if args:
        msg = "fail"
        annots = []
        for t in args:
            if type(t) is Struct and t.functor == "error_msg" and t.args:
                msg = _text(t.args[0])
            else:
                annots.append(t)
        raise IAError(msg, "internal_action", annots)
    return False


@internal_action(".ground")
def ground(ag, args, u):
    return args[0].is_ground()


@internal_action(".atom")
def atom_(ag, args, u):
    t = args[0]
    return type(t) is Struct and not t.args and not t.annots and not t.neg


@internal_action(".number")
def number(ag, args, u):
    return type(args[0]) is Num


@internal_action(".string")
def string(ag, args, u):
    return type(args[0]) is Str


@internal_action(".list")
def list_(ag, args, u):
    return is_list(args[0])


@internal_action(".structure")
def structure(ag, args, u):
    t = args[0]  # Jason: an atom is no structure, the empty list is one
    return (type(t) is Struct and bool(t.args or t.annots or t.neg)) or type(t) is Cons or t is NIL


@internal_action(".literal")
def literal(ag, args, u):
    return type(args[0]) is Struct


@internal_action(".term2string")
def term2string(ag, args, u):
    a, b = args
    if type(a) is not Var and type(b) is Str:
        return str(a) == b.val
    if type(a) is not Var:
        return unify(Str(str(a)), b, u)
    text = b.val if type(b) is Str else str(b)
    try:
        return unify(a, parse_term(text), u)
    except AslSyntaxError:
        # Jason: text that is not a term becomes an atom of that text
        return unify(a, Struct(text), u)


@internal_action(".random")
def random_(ag, args, u):
    if len(args) >= 2 and type(args[0]) is not Var:
        items = list_items(args[0])
        if not items:
            return False
        return unify(args[1], random.choice(items), u)
    return unify(args[0], Num(random.random()), u)


@internal_action(".time")
def time_(ag, args, u):
    now = datetime.datetime.now()
    vals = (now.hour, now.minute, now.second, now.microsecond // 1000)
    return all(unify(a, Num(v), u) for a, v in zip(args, vals))


@internal_action(".date")
def date_(ag, args, u):
    now = datetime.date.today()
    vals = (now.year, now.month - 1, now.day)
    return all(unify(a, Num(v), u) for a, v in zip(args, vals))


@internal_action(".system_time")
def system_time(ag, args, u):
    return unify(args[0], Num(int(time.time() * 1000)), u)


@internal_action(".add_nested_source")
def add_nested_source(ag, args, u):
    t, src, out = args
    return unify(out, _nested(t, src), u)


def _nested(t, src):
    return nested_source(t, src)


@internal_action(".remove_source_annot")
def remove_source_annot(ag, args, u):
    t, out = args
    return unify(out, _unsourced(t), u)


def _unsourced(t):
    if isinstance(t, PlanTerm) and t.plan is not None and t.plan.label is not None:
        p = t.plan
        label = _unsourced(p.label)
        return PlanTerm(plan=Plan(label, p.trigger, p.context, p.body, p.source, p.line, p.src_line))
    if type(t) is Struct:
        return t.with_annots(tuple(a for a in t.annots
                                   if not (type(a) is Struct and a.functor == "source")))
    items = list_items(t)
    if items is not None:
        return make_list([_unsourced(x) for x in items])
    return t


@internal_action(".abolish")
def abolish(ag, args, u):
    from ..semantics.circumstance import Event
    from ..syntax.plans import Rule, Trigger
    pat = args[0]
    if type(pat) is not Struct:
        return True  # Jason: nothing in the belief base matches a formula
    for b in list(ag.bb.candidates(pat)):
        if type(b) is Rule:
            continue
        if unify(pat, b, dict(u)):
            ag.bb.del_annots(b, b.annots)
            ag.C.add_event(Event(Trigger("-", "", b.with_annots(()))))
    return True


_ = (NIL, source)
