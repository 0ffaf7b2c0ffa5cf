"""Logical consequence (Jason's logicalConsequence): contexts, rules, test goals, `not`, `&`, `|`."""
from __future__ import annotations

from typing import Iterable, Iterator, Tuple

from ..syntax.plans import Rule
from ..syntax.terms import Log, Rel, Struct, Term, Var
from .unifier import (Unifier, capply, deref, rel_holds, rename_vars, univ_build, univ_list, unify,
                      unify_gen)


def solve(f: Term, ag, u: Unifier) -> Iterable[Unifier]:
    """The solutions of formula f under u, lazily, in Jason's order.

    A dispatcher rather than a generator: each level of a context (`a & not b`) hands back its
    operand's own iterator, or a tuple for a fixed answer, instead of re-yielding through a
    generator of its own; contexts run in every cycle's option selection.
    """
    tf = type(f)
    if tf is Struct:
        fn = f.functor
        if fn[0] == ".":
            return ag.run_ia_in_context(f, u)
        if not f.args and not f.neg:
            if fn == "true":
                return (u,)
            if fn == "false":
                return ()
        return query(f, ag, u)
    if tf is Log:
        op = f.op
        if op == "&":
            return _conj(f.a, f.b, ag, u)
        if op == "|":
            return _disj(f.a, f.b, ag, u)
        for _ in solve(f.a, ag, u):
            return ()
        return (u,)
    if tf is Rel:
        return _rel(f, ag, u)
    if tf is Var:
        ns = f.ns
        f = deref(f, u)
        if type(f) is Var:
            return _query_any(Var(f.name, ns), ag, u) if ns is not None else ()
        if ns is not None and type(f) is Struct:
            f = f.with_ns(capply(ns, u))
        return solve(f, ag, u)
    return ()


def _conj(a: Term, b: Term, ag, u: Unifier) -> Iterator[Unifier]:
    for u1 in solve(a, ag, u):
        yield from solve(b, ag, u1)


def _disj(a: Term, b: Term, ag, u: Unifier) -> Iterator[Unifier]:
    yield from solve(a, ag, u)
    yield from solve(b, ag, u)


def _rel(f: Rel, ag, u: Unifier) -> Tuple[Unifier, ...]:
    """A relation has one solution or none."""
    op = f.op
    a = capply(f.a, u)
    b = capply(f.b, u)
    if op == "=":
        return _unified(a, b, u)
    if op == "=..":
        if type(a) is Var:
            return _unified(a, univ_build(b), u)
        return _unified(b, univ_list(a), u)
    return (u,) if rel_holds(op, a, b) else ()


def _unified(x, y, u: Unifier) -> Tuple[Unifier, ...]:
    """The one solution of `x = y` under u (u itself untouched), or none; y None has none."""
    if y is not None:
        u2 = dict(u)
        if unify(x, y, u2):
            return (u2,)
    return ()


def query(lit: Struct, ag, u: Unifier) -> Iterable[Unifier]:
    """Beliefs and rules that answer lit, in belief-base order."""
    if lit.ns is not None and type(lit.ns) is Var:
        ns = deref(lit.ns, u)
        if type(ns) is not Var:
            lit = lit.with_ns(ns)
    cands = ag.bb.candidates(lit)
    if not cands:
        return ()  # no generator for a belief that is not there (`not charging`)
    if len(cands) == 1 and not lit.annots and type(cands[0]) is not Rule:
        # one fact (`line(center)`): one answer or none, without a generator either
        u2 = dict(u)
        return (u2,) if unify(lit, cands[0], u2) else ()
    return _answers(lit, cands, ag, u)


def _answers(lit: Struct, cands, ag, u: Unifier) -> Iterator[Unifier]:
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
