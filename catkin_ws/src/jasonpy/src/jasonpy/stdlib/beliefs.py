"""Belief-base internal actions beyond +/-: .belief .asserta .assertz .relevant_rules .list_rules, and
term copies (.add_annot .copy_term .rename_apart)."""
from __future__ import annotations

from ..semantics.circumstance import Event
from ..semantics.reasoning_cycle import IAError
from ..semantics.unifier import rename_vars, unify
from ..syntax.plans import Rule, Trigger
from ..syntax.terms import SOURCE_SELF, TRUE, Struct, Term, list_items, make_list
from . import internal_action


def _literal(t: Term, what: str) -> Struct:
    if type(t) is not Struct:
        raise IAError(f"{what}: {t} is not a literal", "wrong_arguments")
    return t


@internal_action(".belief")
def belief(ag, args, u):
    """Beliefs (and facts written as rules `p :- true`) that unify, never other rules."""
    pat = _literal(args[0], ".belief")
    for b in list(ag.bb.candidates(pat)):
        if type(b) is Rule:
            if b.body != TRUE:
                continue
            b = b.head
        u2 = dict(u)
        if unify(pat, b, u2):
            yield u2


def _assert(ag, lit: Struct, end: bool) -> bool:
    # Jason's brf, then updateEvents with no intention: an external event, the plan goes on
    added = ag.bb.add(lit, end=end)
    if added:
        ag.C.add_event(Event(Trigger("+", "", added)))
    return True


@internal_action(".asserta")
def asserta(ag, args, u):
    lit = _literal(args[0], ".asserta")
    return _assert(ag, lit if lit.has_source() else lit.add_annots((SOURCE_SELF,)), end=False)


@internal_action(".assertz")
def assertz(ag, args, u):
    lit = _literal(args[0], ".assertz")
    return _assert(ag, lit if lit.has_source() else lit.add_annots((SOURCE_SELF,)), end=True)


@internal_action(".relevant_rules")
def relevant_rules(ag, args, u):
    pat = _literal(args[0], ".relevant_rules")
    out = [RuleTerm(r) for r in ag.bb.candidates(pat)
           if type(r) is Rule and unify(pat, r.head, dict(u))]
    return unify(args[1], make_list(out), u)


@internal_action(".list_rules")
def list_rules(ag, args, u):
    for b in ag.bb:
        if type(b) is Rule:
            ag.arch.print_line(f"{b}.")
    return True


class RuleTerm(Struct):
    """A rule as a term (`.relevant_rules`), printed `head :- body` as Jason does."""
    __slots__ = ("rule",)

    def __init__(self, rule: Rule) -> None:
        h = rule.head
        super().__init__(h.functor, h.args, h.annots, h.neg)
        self.rule = rule

    def __repr__(self) -> str:
        return str(self.rule)

    __str__ = __repr__


def _annotated(t: Term, annot: Term) -> Term:
    items = list_items(t)
    if items is not None:
        return make_list([_annotated(x, annot) for x in items])
    if type(t) is Struct:
        return t.add_annots((annot,))
    return t


@internal_action(".add_annot")
def add_annot(ag, args, u):
    return unify(_annotated(args[0], args[1]), args[2], u)


@internal_action(".copy_term")
def copy_term(ag, args, u):
    return unify(args[1], rename_vars(args[0], {}), u)


@internal_action(".rename_apart")
def rename_apart(ag, args, u):
    return unify(args[1], rename_vars(args[0], {}), u)
