"""Logical consequence (Jason's logicalConsequence): contexts, rules, test goals, `not`, `&`, `|`."""
from __future__ import annotations

from typing import Iterator

from ..syntax.plans import Rule
from ..syntax.terms import Log, Rel, Struct, Term, Var
from .unifier import (Unifier, capply, deref, rel_holds, rename_vars, univ_build, univ_list, unify,
                      unify_gen)


def solve(f: Term, ag, u: Unifier) -> Iterator[Unifier]:
    tf = type(f)
    if tf is Var:
        ns = f.ns
        f = deref(f, u)
        tf = type(f)
        if tf is Var:
            if ns is not None:
                yield from _query_any(Var(f.name, ns), ag, u)
            return
        if ns is not None and tf is Struct:
            f = f.with_ns(capply(ns, u))
    if tf is Struct:
        fn = f.functor
        if fn[0] == ".":
            yield from ag.run_ia_in_context(f, u)
            return
        if not f.args and not f.neg:
            if fn == "true":
                yield u
                return
            if fn == "false":
                return
        yield from query(f, ag, u)
        return
    if tf is Log:
        op = f.op
        if op == "&":
            b = f.b
            for u1 in solve(f.a, ag, u):
                yield from solve(b, ag, u1)
        elif op == "|":
            yield from solve(f.a, ag, u)
            yield from solve(f.b, ag, u)
        else:
            for _ in solve(f.a, ag, u):
                return
            yield u
        return
    if tf is Rel:
        yield from _rel(f, ag, u)
        return


def _rel(f: Rel, ag, u: Unifier) -> Iterator[Unifier]:
    op = f.op
    a = capply(f.a, u)
    b = capply(f.b, u)
    if op == "=":
        yield from _unified(a, b, u)
    elif op == "=..":
        if type(a) is Var:
            yield from _unified(a, univ_build(b), u)
        else:
            yield from _unified(b, univ_list(a), u)
    elif rel_holds(op, a, b):
        yield u


def _unified(x, y, u: Unifier) -> Iterator[Unifier]:
    """The one solution of `x = y` under u (u itself untouched), or none; y None has none."""
    if y is not None:
        u2 = dict(u)
        if unify(x, y, u2):
            yield u2


def query(lit: Struct, ag, u: Unifier) -> Iterator[Unifier]:
    """Beliefs and rules that answer lit, in belief-base order."""
    if lit.ns is not None and type(lit.ns) is Var:
        ns = deref(lit.ns, u)
        if type(ns) is not Var:
            lit = lit.with_ns(ns)
    cands = ag.bb.candidates(lit)
    if not cands:
        return
    for b in list(cands) if len(cands) > 1 else cands:
        if type(b) is Rule:
            m = {}
            head = rename_vars(b.head, m)
            body = rename_vars(b.body, m)
            u2 = dict(u)
            if unify(lit, head, u2):
                yield from solve(body, ag, u2)
        else:
            if lit.annots:
                yield from unify_gen(lit, b, u)
            else:
                u2 = dict(u)
                if unify(lit, b, u2):
                    yield u2


def _query_any(v: Var, ag, u: Unifier) -> Iterator[Unifier]:
    """`ns::X` as a query: every belief of the namespace (Jason iterates the whole belief base)."""
    for b in ag.bb.every_belief():
        if type(b) is Struct:
            u2 = dict(u)
            if unify(v, b, u2):
                yield u2


def first(f: Term, ag, u: Unifier):
    for s in solve(f, ag, u):
        return s
    return None
