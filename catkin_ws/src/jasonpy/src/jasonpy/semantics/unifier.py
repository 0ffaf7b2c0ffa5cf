"""Unification over a plain dict unifier (var name -> term), substitution (capply) and arithmetic."""
from __future__ import annotations

import logging
import math
from typing import Dict, Iterator, Optional

from ..syntax.terms import (DEFAULT_NS, AnnTail, AnnVar, Arith, Cons, Log, NIL, Num, OpNode, PlanTerm, Rel, Str,
                            Struct, Term, Var, compare, fresh_var, list_items, ns_term)

Unifier = Dict[str, Term]
log = logging.getLogger("jasonpy")

# arithmetic functions: (name, arity) -> python function over evaluated terms; filled by stdlib
ARITH_FUNCS: Dict[tuple, object] = {}
# the agent whose cycle runs: `.count(F)` in an expression queries its belief base (Jason's ts)
current_agent: list = [None]
# `math.pi`, `system.time`: a function of no arguments, parsed as Arith(FUNC0, name)
FUNC0 = "func0"


class NoValue(Exception):
    pass


def deref(t: Term, u: Unifier) -> Term:
    while type(t) is Var:
        v = u.get(t.name)
        if v is None:
            return t
        t = v
    return t


def unify(a: Term, b: Term, u: Unifier) -> bool:
    """Unify a with b, extending u in place (callers copy u first if they must undo).

    For literals, a's annotations must be a subset of b's (Jason's rule: query/plan side first).
    """
    while type(a) is Var:
        v = u.get(a.name)
        if v is None:
            break
        a = v
    while type(b) is Var:
        v = u.get(b.name)
        if v is None:
            break
        b = v
    ta = type(a)
    tb = type(b)
    if ta is Var:
        if tb is Var and b.name == a.name:
            return True
        if tb is Arith:
            b = capply(b, u)
        elif a.ns is not None or b.ns is not None:
            return _bind_ns(a, b, u)
        u[a.name] = b
        return True
    if tb is Var:
        if ta is Arith:
            a = capply(a, u)
        elif b.ns is not None or a.ns is not None:
            return _bind_ns(b, a, u)
        u[b.name] = a
        return True
    if ta is Struct:
        if tb is not Struct:
            if tb is Arith:
                b2 = capply(b, u)
                return type(b2) is not Arith and unify(a, b2, u)
            return False
        if a.functor != b.functor or a.neg != b.neg:
            return False
        if a.ns is not b.ns and not unify_ns(a.ns, b.ns, u):
            return False
        aa, ba = a.args, b.args
        if len(aa) != len(ba):
            return False
        for x, y in zip(aa, ba):
            if not unify(x, y, u):
                return False
        if a.annots:
            return annots_subset(a.annots, b.annots, u)
        return True
    if ta is Num:
        if tb is Num:
            return a.val == b.val
        if tb is Arith or tb is Struct:
            b2 = capply(b, u)
            return type(b2) is Num and b2.val == a.val
        return False
    if ta is Cons:
        while type(a) is Cons and type(b) is Cons:
            if not unify(a.head, b.head, u):
                return False
            a = deref(a.tail, u)
            b = deref(b.tail, u)
        if (type(a) is Cons and type(b) is not Var) or (type(b) is Cons and type(a) is not Var):
            return False
        return unify(a, b, u)
    if a is NIL:
        return b is NIL
    if ta is Str:
        return tb is Str and a.val == b.val
    if ta is Arith:
        a2 = capply(a, u)
        if type(a2) is not Arith:
            return unify(a2, b, u)
        if tb is Arith:
            b2 = capply(b, u)
            if type(b2) is not Arith:
                return False
            return _unify_operands(a, b, u)
        return False
    if ta is Rel or ta is Log:
        return tb is ta and _unify_operands(a, b, u)
    if ta is AnnVar:
        return _unify_annotated_var(a, b, u)
    if tb is AnnVar:
        return _unify_annotated_var(b, a, u)
    return a == b


def unify_ns(x, y, u: Unifier) -> bool:
    """Two namespaces (None: the default one) unify as atoms, except that a variable never takes a
    local namespace (`#1priv`, Jason's Unifier.bind)."""
    x = deref(DEFAULT_NS if x is None else x, u)
    y = deref(DEFAULT_NS if y is None else y, u)
    if type(x) is Var:
        if type(y) is Var:
            if x.name != y.name:
                u[x.name] = y
            return True
        if y.functor[0] == "#":
            return False
        u[x.name] = y
        return True
    if type(y) is Var:
        return unify_ns(y, x, u)
    return x.functor == y.functor


def _bind_ns(v: Var, val: Term, u: Unifier) -> bool:
    """Bind v when a namespace is involved: v's namespace must unify with the literal's, and v
    takes the literal without it (Jason's Unifier.bind and unifyTerms of two variables)."""
    tv = type(val)
    if tv is Var:
        if not unify_ns(v.ns, val.ns, u):
            return False
    elif tv is Struct:
        if not unify_ns(v.ns, val.ns, u) or val.functor[0] == "#":
            return False
        if val.ns is not None:
            val = val.with_ns(None)
    u[v.name] = val
    return True


def _unify_annotated_var(a: AnnVar, b: Term, u: Unifier) -> bool:
    v = u.get(a.name)
    if v is not None:
        v = deref(v, u)
        return type(v) is Struct and unify(v.add_annots(a.annots), b, u)
    if type(b) is not Struct or b.ns is not None or not annots_subset(a.annots, b.annots, u):
        return False
    u[a.name] = b.with_annots(())
    return True


def _unify_operands(a: OpNode, b: OpNode, u: Unifier) -> bool:
    """Two operator nodes of one kind: same operator, operands unify pairwise."""
    if a.op != b.op or not unify(a.a, b.a, u):
        return False
    if a.b is None or b.b is None:
        return a.b is None and b.b is None
    return unify(a.b, b.b, u)


def annots_subset(aa, ba, u: Unifier) -> bool:
    """Deterministic subset test (first matching annotation for each)."""
    # tails (`p[a|T]`) are looked for only off the common path: a non-ground annotation, or a miss
    for x in aa:
        if x.is_ground() and type(x) is Struct:
            if x in ba:
                continue
            return type(ba[-1]) is AnnTail and _annots_subset_tail(aa, ba, u) if ba else False
        if type(x) is AnnTail:
            return _annots_subset_tail(aa, ba, u)
        for y in ba:
            u2 = dict(u)
            if unify(x, y, u2):
                u.clear()
                u.update(u2)
                break
        else:
            return type(ba[-1]) is AnnTail and _annots_subset_tail(aa, ba, u) if ba else False
    return True


def _split_tail(annots):
    if annots and type(annots[-1]) is AnnTail:
        return list(annots[:-1]), Var(annots[-1].name)
    return list(annots), None


def _annots_subset_tail(aa, ba, u: Unifier) -> bool:
    """Jason's Pred.hasSubsetAnnot when a tail is involved: each of a's annotations consumes the
    first of b's it unifies with; one b lacks goes to b's tail; a's tail gets what b has left."""
    items, a_tail = _split_tail(aa)
    rest, b_tail = _split_tail(ba)
    extra = []
    b_tail_kept = b_tail is not None
    for x in items:
        for k, y in enumerate(rest):
            u2 = dict(u)
            if unify(x, y, u2):
                u.clear()
                u.update(u2)
                if k == len(rest) - 1:
                    # Jason's ListTermImpl iterator drops the tail with the last element it removes
                    b_tail_kept = False
                del rest[k]
                break
        else:
            if b_tail is None:
                return False
            extra.append(capply(x, u))
    if extra and not unify(b_tail, _annot_list(extra, NIL), u):
        return False
    if a_tail is not None:
        return unify(a_tail, _annot_list(rest, b_tail if b_tail_kept else NIL), u)
    return True


def _annot_list(items, tail):
    out = tail
    for x in reversed(items):
        out = Cons(x, out)
    return out


def unify_gen(a: Struct, b: Struct, u: Unifier) -> Iterator[Unifier]:
    """All unifiers of literal a with literal b, backtracking over a's annotations (queries)."""
    if not a.annots:
        u2 = dict(u)
        if unify(a, b, u2):
            yield u2
        return
    if a.functor != b.functor or a.neg != b.neg or len(a.args) != len(b.args):
        return
    u2 = dict(u)
    if a.ns is not b.ns and not unify_ns(a.ns, b.ns, u2):
        return
    for x, y in zip(a.args, b.args):
        if not unify(x, y, u2):
            return
    if type(a.annots[-1]) is AnnTail:
        # Jason does not backtrack over the annotations of a query with a tail (p[A|R])
        if annots_subset(a.annots, b.annots, u2):
            yield u2
        return
    yield from _annots_gen(a.annots, 0, b.annots, u2)


def _annots_gen(aa, i, ba, u):
    if i == len(aa):
        yield u
        return
    x = aa[i]
    if type(x) is Struct and x.is_ground():
        if x in ba:
            yield from _annots_gen(aa, i + 1, ba, u)
        return
    for y in ba:
        u2 = dict(u)
        if unify(x, y, u2):
            yield from _annots_gen(aa, i + 1, ba, u2)


# ---------------------------------------------------------------------------------------------

def capply(t: Term, u: Unifier) -> Term:
    """The term with u applied; ground arithmetic is evaluated (Jason's capply)."""
    tt = type(t)
    if tt is Var:
        v = u.get(t.name)
        if v is None:
            if t.ns is not None and type(t.ns) is Var:
                return Var(t.name, _capply_ns(t.ns, u))
            return t
        v = capply(v, u)
        if t.ns is not None and type(v) is Struct:
            # `NS::X`: the value in the variable's namespace (Jason's VarTerm.capply)
            return v.with_ns(_capply_ns(t.ns, u))
        return v
    if tt is Struct:
        ns = t.ns
        if ns is not None and type(ns) is Var:
            ns = _capply_ns(ns, u)
            if not t.args and not t.annots:
                return Struct(t.functor, (), (), t.neg, ns)
        elif not t.args and not t.annots:
            return t
        args = tuple([capply(a, u) for a in t.args]) if t.args else ()
        # a function's name has a dot in it (Jason's parser looks for one only then): the common
        # literal costs no lookup
        f = ARITH_FUNCS.get((t.functor, len(args))) if args and "." in t.functor else None
        if f is not None:
            if getattr(f, "over_beliefs", False):  # `.count(b(_))`: a query, ground or not
                return evaluate_func(t.functor, f, (current_agent[0],) + args)
            if all(x.is_ground() for x in args):
                return evaluate_func(t.functor, f, args)
        annots = t.annots
        if annots:
            for a in annots:  # a loop, not all(genexpr): most annotations are ground sources
                if not a.is_ground():
                    annots = capply_annots(annots, u)
                    break
        return Struct(t.functor, args, annots, t.neg, ns)
    if tt is Cons:
        items = []
        while type(t) is Cons:
            items.append(capply(t.head, u))
            t = t.tail
            if type(t) is Var:
                t = deref(t, u)
        tail = capply(t, u) if t is not NIL else NIL
        for x in reversed(items):
            tail = Cons(x, tail)
        return tail
    if tt is Arith:
        if t.op is FUNC0:  # the marker object itself (parser.py), never a parsed operator
            return evaluate_func(t.a.functor, ARITH_FUNCS[(t.a.functor, 0)], ())
        a = capply(t.a, u)
        b = capply(t.b, u) if t.b is not None else None
        if a.is_ground() and (b is None or b.is_ground()):
            return Num(arith_eval(t.op, a, b))
        return Arith(t.op, a, b)
    if tt is Rel or tt is Log:
        return t.map(capply, u)
    if tt is AnnVar:
        annots = capply_annots(t.annots, u)
        v = u.get(t.name)
        if v is not None:
            v = capply(v, u)
            return v.add_annots(annots) if type(v) is Struct else v
        return AnnVar(t.name, annots)
    return t


def _capply_ns(ns: Term, u: Unifier) -> Term:
    v = deref(ns, u)
    return None if type(v) is Struct and v.functor == "default" else v


def capply_annots(annots, u: Unifier):
    """Annotations with u applied, sorted; a bound tail is spread into them (Jason's Pred.capply)."""
    from ..syntax.terms import merge_annots
    items, tail = _split_tail(annots)
    out = [capply(a, u) for a in items]
    if tail is not None:
        v = deref(tail, u)
        while type(v) is Cons:
            out.append(capply(v.head, u))
            v = deref(v.tail, u)
        if type(v) is Var:
            out.append(AnnTail(v.name))
    return merge_annots((), out)


def evaluate_func(name, f, args) -> Term:
    try:
        r = f(*args)
    except (TypeError, ValueError, ZeroDivisionError, OverflowError) as e:
        log.warning("arithmetic function %s%s failed: %s", name, tuple(map(str, args)), e)
        return Num(math.nan)
    return r if isinstance(r, Term) else Num(r)


def _num(t: Term) -> float:
    if type(t) is Num:
        return t.val
    log.warning("ArithExpr: operand '%s' is not numeric", t)
    return math.nan


def arith_eval(op: str, a: Term, b: Optional[Term]) -> float:
    x = _num(a)
    if b is None:
        return -x
    y = _num(b)
    try:
        if op == "+":
            return x + y
        if op == "-":
            return x - y
        if op == "*":
            return x * y
        if op == "/":
            if y == 0:
                return math.nan if x == 0 or x != x else math.copysign(math.inf, x) * math.copysign(1, y)
            return x / y
        if op == "div":
            if y == 0:
                raise ZeroDivisionError
            return float(math.trunc(x / y)) if abs(x) < 2 ** 52 else float(int(x) // int(y))
        if op == "mod":
            if y == 0:
                return math.nan
            return math.fmod(x, y)
        if op == "**":
            return math.pow(x, y)
    except (OverflowError, ValueError, ZeroDivisionError):
        return math.nan
    raise ValueError(op)


# ---------------------------------------------------------------------------------------------

def rename_vars(t: Term, mapping: Dict[str, Var]) -> Term:
    """Copy of t whose variables are fresh (Jason's makeVarsAnnon); mapping is filled in."""
    tt = type(t)
    if tt is Var:
        v = mapping.get(t.name)
        if v is None:
            v = mapping[t.name] = fresh_var(t.name.lstrip("_0123456789") if not t.name.startswith("_") else "")
        if t.ns is not None:
            return Var(v.name, rename_vars(t.ns, mapping))
        return v
    if tt is Struct:
        if t.is_ground():
            return t
        return Struct(t.functor, tuple(rename_vars(a, mapping) for a in t.args),
                      tuple(rename_vars(a, mapping) for a in t.annots), t.neg,
                      rename_vars(t.ns, mapping) if t.ns is not None else None)
    if tt is Cons:
        return Cons(rename_vars(t.head, mapping), rename_vars(t.tail, mapping))
    if tt is Arith or tt is Rel or tt is Log:
        return t.map(rename_vars, mapping)
    if tt is AnnVar:
        return AnnVar(rename_vars(Var(t.name), mapping).name,
                      tuple(rename_vars(a, mapping) for a in t.annots))
    if tt is AnnTail:
        return AnnTail(rename_vars(Var(t.name), mapping).name)
    return t


def var_occurrences(t: Term) -> Iterator[str]:
    """Names of the variables of `t`, once per occurrence, annotations included (lint's singletons)."""
    tt = type(t)
    if tt is Var:
        yield t.name
        if t.ns is not None:
            yield from var_occurrences(t.ns)
    elif tt is Struct:
        if t.ns is not None:
            yield from var_occurrences(t.ns)
        for a in t.args:
            yield from var_occurrences(a)
        for a in t.annots:
            yield from var_occurrences(a)
    elif tt is Cons:
        yield from var_occurrences(t.head)
        yield from var_occurrences(t.tail)
    elif tt is AnnVar:
        yield t.name
        for a in t.annots:
            yield from var_occurrences(a)
    elif tt is AnnTail:
        yield t.name
    elif tt in (Arith, Rel, Log):
        yield from var_occurrences(t.a)
        if t.b is not None:
            yield from var_occurrences(t.b)


def rel_holds(op: str, a: Term, b: Term) -> bool:
    if op == "==":
        return a == b or _equal_but_tails(a, b)
    if op == "\\==":
        return a != b and not _equal_but_tails(a, b)
    if type(a) is Num and type(b) is Num:
        x, y = a.val, b.val
        if op == "<":
            return x < y
        if op == "<=":
            return x <= y
        if op == ">":
            return x > y
        return x >= y
    c = compare(a, b)
    if op == "<":
        return c < 0
    if op == "<=":
        return c <= 0
    if op == ">":
        return c > 0
    return c >= 0


def _equal_but_tails(a: Term, b: Term) -> bool:
    """Jason's == does not look at annotation tails: `b[y|T] == b[y]` holds."""
    if type(a) is not Struct or type(b) is not Struct:
        return False
    ta = bool(a.annots) and type(a.annots[-1]) is AnnTail
    tb = bool(b.annots) and type(b.annots[-1]) is AnnTail
    if not (ta or tb):
        return False
    return a.with_annots(tuple(_split_tail(a.annots)[0])) == b.with_annots(tuple(_split_tail(b.annots)[0]))


def univ_list(t: Term) -> Optional[Term]:
    from ..syntax.terms import make_list
    if type(t) is Struct:
        # Jason prints a strongly negated functor with its `~` (an atom `~q`)
        functor = Struct("~" + t.functor if t.neg else t.functor)
        items, tail = _split_tail(t.annots)
        return make_list([ns_term(t.ns), functor, make_list(t.args), make_list(items, tail or NIL)])
    if type(t) in (Num, Str):
        return make_list([t, NIL, NIL])
    return None


def univ_build(lst: Term) -> Optional[Term]:
    from ..syntax.terms import merge_annots
    items = list_items(lst)
    if items is None:
        return None
    ns = None
    if len(items) == 4:
        ns = items[0]
        if type(ns) is Struct and ns.functor == "default":
            ns = None
        items = items[1:]
    if len(items) == 2:
        items = items + [NIL]
    if len(items) != 3 or type(items[0]) is not Struct:
        return None
    args = list_items(items[1])
    annots = list_items(items[2])
    if annots is None:  # a list with a tail variable: the annotations' tail (`p[a|T]`)
        annots = []
        t = items[2]
        while type(t) is Cons:
            annots.append(t.head)
            t = t.tail
        if type(t) is not Var:
            return None
        annots.append(AnnTail(t.name))
    if args is None:
        return None
    f = items[0].functor
    if items[0].neg:  # `~r` written in the list
        return Struct(f, tuple(args), merge_annots((), annots), True, ns)
    neg = f.startswith("~") and len(f) > 1
    return Struct(f[1:] if neg else f, tuple(args), merge_annots((), annots), neg, ns)


def is_list(t: Term) -> bool:
    return type(t) is Cons or t is NIL


_ = (PlanTerm,)


def each_unifier(var, values, u):
    """For each of `values` that unifies with `var` under `u`: a copy of `u` with that binding (the
    solutions of an internal action that enumerates, e.g. .member, .namespace)."""
    for v in list(values):
        u2 = dict(u)
        if unify(var, v, u2):
            yield u2
