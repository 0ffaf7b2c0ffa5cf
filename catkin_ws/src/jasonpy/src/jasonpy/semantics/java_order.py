"""The order in which Jason's `java.util.HashSet`s of percepts iterate (Agent.buf), so that percepts
arriving or leaving together make their events in Jason's order, not in the order perceived.

A HashSet iterates its table bucket by bucket (bucket = spread hash & (capacity - 1)) and, within a
bucket, in insertion order; the capacity starts at 16 and doubles when the set holds more than 3/4 of
it. The hash is Jason's Literal.hashCode: annotations play no part.
"""
from __future__ import annotations

import math
from typing import Dict

from ..syntax.terms import Cons, NIL, Num, Str, Struct, Term, Var

_M = 0xFFFFFFFF


def string_hash(s: str) -> int:
    """Java's String.hashCode over UTF-16 code units, as an unsigned 32-bit number."""
    h = 0
    if s.isascii():
        for ch in s:
            h = (31 * h + ord(ch)) & _M
        return h
    data = s.encode("utf-16-be")
    for i in range(0, len(data), 2):
        h = (31 * h + (data[i] << 8 | data[i + 1])) & _M
    return h


_DEFAULT_NS = string_hash("default")


def term_hash(t: Term) -> int:
    """Jason's hashCode of a term (Atom, Structure, LiteralImpl, NumberTermImpl, StringTermImpl,
    ListTermImpl, VarTerm)."""
    tt = type(t)
    if tt is Struct:
        h = string_hash(t.functor) + (_DEFAULT_NS if t.ns is None else term_hash(t.ns))
        for i, a in enumerate(t.args):
            h += (i + 7) * term_hash(a)
        if t.neg:
            h += 3271
        return h & _M
    if tt is Num:
        v = t.val
        if v < 0:
            # Jason reads `-3` as the expression -(3), a structure "-" of one argument
            return (string_hash("-") + _DEFAULT_NS + 7 * term_hash(Num(-v))) & _M
        iv = 0 if math.isnan(v) else int(max(-2 ** 31, min(2 ** 31 - 1, v)))
        return (37 * iv) & _M
    if tt is Str:
        return string_hash(t.val)
    if tt is Cons:
        return (37 + term_hash(t.head) + term_hash(t.tail)) & _M
    if t is NIL:
        return 37
    if tt is Var:
        return string_hash(t.name)
    return string_hash(str(t))


def capacity(n: int) -> int:
    """The table size of a HashSet that has held n elements at most."""
    cap = 16
    while n > cap * 3 // 4:
        cap *= 2
    return cap


_cache: Dict[tuple, int] = {}


def bucket(lit: Struct, cap: int) -> int:
    """The bucket of lit in a HashSet table of cap entries."""
    k = lit.key()
    h = _cache.get(k)
    if h is None:
        h = term_hash(lit)
        h ^= h >> 16
        if len(_cache) < 100000:
            _cache[k] = h
    return h & (cap - 1)


def namespace_order(namespaces) -> list:
    """The namespaces (None: the default one) in the order Jason's ConcurrentHashMap of them
    iterates (DefaultBeliefBase.nameSpaces): by bucket of the atom's hash, insertion order within
    one; the table starts at 16 and doubles when it reaches 3/4 full."""
    cap = 16
    while len(namespaces) >= cap * 3 // 4:
        cap *= 2

    def slot(ns) -> int:
        h = _DEFAULT_NS if ns is None else term_hash(ns)
        return ((h ^ (h >> 16)) & 0x7FFFFFFF) & (cap - 1)
    return sorted(namespaces, key=slot)
