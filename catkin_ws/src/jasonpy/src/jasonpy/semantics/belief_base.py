"""Belief base: beliefs and rules indexed by predicate indicator, in Jason's order (new ones in front)."""
from __future__ import annotations

from typing import Dict, Iterator, List, Optional

from ..syntax.plans import Rule
from ..syntax.terms import SOURCE_PERCEPT, Struct, Var
from .java_order import chm_order, namespace_order, predicate_hash


class _Entry:
    __slots__ = ("items", "by_key")

    def __init__(self) -> None:
        self.items: List = []          # Struct beliefs and Rule objects, front first
        self.by_key: Dict = {}         # structure key -> Struct belief


def _pi(lit: Struct):
    if lit.ns is None:
        return (lit.functor, len(lit.args), lit.neg)
    return (lit.functor, len(lit.args), lit.neg, lit.ns)


class BeliefBase:
    """Jason's DefaultBeliefBase semantics: one copy per structure, annotations merged on re-adding."""

    def __init__(self) -> None:
        self.entries: Dict[tuple, _Entry] = {}
        self.percepts: Dict[tuple, Struct] = {}   # key -> belief currently carrying source(percept)
        self.size = 0
        # Jason's BB keeps a map per namespace, made by the first belief in it and never removed, in
        # the order made (java_order.namespace_order iterates them as Jason's map does); `kqml`
        # comes with the KQML rules, after a program's initial beliefs (Agent.load)
        self.namespaces: List[Optional[Struct]] = [None]
        self.ns_props: Dict = {}  # namespace -> {key atom: value} (.namespace_set_prop)

    def candidates(self, lit: Struct) -> List:
        if lit.ns is None:
            e = self.entries.get((lit.functor, len(lit.args), lit.neg))
        elif type(lit.ns) is Var:
            return self._in_every_namespace(lit)
        else:
            e = self.entries.get((lit.functor, len(lit.args), lit.neg, lit.ns))
        return e.items if e is not None else ()

    def _in_every_namespace(self, lit: Struct) -> List:
        """`NS::b(X)`: b's beliefs of every namespace, in the order Jason's map of them iterates."""
        out: List = []
        for ns in namespace_order(self.namespaces):
            pi = (lit.functor, len(lit.args), lit.neg) if ns is None else (lit.functor, len(lit.args), lit.neg, ns)
            e = self.entries.get(pi)
            if e is not None:
                out.extend(e.items)
        return out

    def every_belief(self) -> List:
        """Beliefs and rules of every namespace, namespace by namespace in Jason's order, and within
        one by predicate in the order of its ConcurrentHashMap of them (exact while none of its
        predicates has been emptied and made again: the simulation knows only the live ones)."""
        by_ns: Dict = {}
        for pi in self.entries:
            by_ns.setdefault(pi[3] if len(pi) > 3 else None, []).append(pi)
        out: List = []
        for ns in namespace_order(self.namespaces):
            for pi in chm_order(by_ns.get(ns, ()), hash_of=lambda pi: predicate_hash(pi[0], pi[1], pi[2], ns)):
                out.extend(self.entries[pi].items)
        return out

    def register(self, ns) -> None:
        """A namespace made without a belief (Jason's kqmlPlans.asl rules, which jasonpy runs in Python)."""
        self._register(ns)

    def _register(self, ns) -> None:
        if ns not in self.namespaces:
            self.namespaces.append(ns)

    def contains(self, lit: Struct) -> Optional[Struct]:
        e = self.entries.get(_pi(lit))
        if e is None:
            return None
        return e.by_key.get(lit.key())

    def _replace(self, e: _Entry, old: Struct, new: Struct) -> None:
        e.items[e.items.index(old)] = new
        k = old.key()
        e.by_key[k] = new
        if SOURCE_PERCEPT in new.annots:
            self.percepts[k] = new
        else:
            self.percepts.pop(k, None)

    def add(self, lit: Struct, end: bool = False):
        """What changed, falsy when nothing did: lit for a new belief, lit with only the annotations
        it added to a belief already there (Jason's event literal), False otherwise."""
        pi = (lit.functor, len(lit.args), lit.neg) if lit.ns is None else _pi(lit)
        e = self.entries.get(pi)
        if e is None:
            e = self.entries[pi] = _Entry()
            if lit.ns is not None:
                self._register(lit.ns)
        k = (lit.functor, lit.neg, lit.args) if lit.ns is None else lit.key()
        old = e.by_key.get(k)
        if old is not None:
            new_annots = [a for a in lit.annots if a not in old.annots]
            if not new_annots:
                return False
            self._replace(e, old, old.add_annots(new_annots))
            return lit.with_annots(tuple(new_annots))
        if end:
            e.items.append(lit)
        else:
            e.items.insert(0, lit)
        e.by_key[k] = lit
        if SOURCE_PERCEPT in lit.annots:
            self.percepts[k] = lit
        self.size += 1
        return lit

    def add_rule(self, rule: Rule, end: bool = False) -> None:
        pi = _pi(rule.head)
        e = self.entries.get(pi)
        if e is None:
            e = self.entries[pi] = _Entry()
            if rule.head.ns is not None:
                self._register(rule.head.ns)
        if end:
            e.items.append(rule)
        else:
            e.items.insert(0, rule)
        self.size += 1

    def del_annots(self, bel: Struct, annots) -> Optional[Struct]:
        """Remove annotations from a stored belief; drops it when no source is left. Returns the
        remaining belief, or None when it was removed."""
        e = self.entries[_pi(bel)]
        new = bel.with_annots(tuple(a for a in bel.annots if a not in annots))
        if not new.has_source():
            self._drop(e, bel)
            return None
        if new.annots != bel.annots:
            self._replace(e, bel, new)
        return new

    def _drop(self, e: _Entry, bel: Struct) -> None:
        e.items.remove(bel)
        k = bel.key()
        e.by_key.pop(k, None)
        self.percepts.pop(k, None)
        self.size -= 1
        if not e.items:
            del self.entries[_pi(bel)]

    def remove(self, lit: Struct) -> bool:
        """Jason's BB.remove: lit's annotations (a subset of the stored ones) are taken away."""
        bl = self.contains(lit)
        if bl is None:
            return False
        if not all(a in bl.annots for a in lit.annots):
            return False
        changed = any(a in bl.annots for a in lit.annots)
        rest = self.del_annots(bl, lit.annots)
        return rest is None or changed

    def remove_rule(self, rule: Rule) -> None:
        e = self.entries[_pi(rule.head)]
        e.items.remove(rule)
        self.size -= 1
        if not e.items:
            del self.entries[_pi(rule.head)]

    def __iter__(self) -> Iterator:
        for e in list(self.entries.values()):
            yield from list(e.items)

    def __len__(self) -> int:
        return self.size

