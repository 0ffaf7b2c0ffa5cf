"""The order in which Jason's `java.util.HashSet`s of percepts iterate (Agent.buf), so that percepts
arriving or leaving together make their events in Jason's order, not in the order perceived.

A HashSet iterates its table bucket by bucket (bucket = spread hash & (capacity - 1)) and, within a
bucket, in insertion order; the capacity starts at 16 and doubles when the set holds more than 3/4 of
it. The hash is Jason's Literal.hashCode: annotations play no part.
"""
from __future__ import annotations

import math
from typing import Dict, List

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


def _spread(h: int) -> int:
    """HashMap.hash / ConcurrentHashMap.spread: the high half folded into the low one."""
    return (h ^ (h >> 16)) & 0x7FFFFFFF


def _ns_hash(ns) -> int:
    # an Atom's hashCode: its functor's plus its namespace's (always the default one here)
    return _DEFAULT_NS if ns is None else term_hash(ns)


def chm_order(keys, hash_of=_ns_hash) -> list:
    """The order a java.util.concurrent.ConcurrentHashMap iterates keys inserted in this order (none
    removed): bin by bin, each bin's list appended to. It starts with 16 bins and doubles when it
    holds 3/4 of them; its transfer keeps the tail of a bin that goes one way (lastRun) and puts the
    nodes before it in front of that tail in reverse order: not the insertion order any more.
    (A bin of 8 keys would make Java resize early or build a tree: not modelled.)"""
    n = 16
    table: List[list] = [[] for _ in range(n)]
    for size, k in enumerate(keys, 1):
        h = _spread(hash_of(k))
        table[h & (n - 1)].append((h, k))
        while size >= n - (n >> 2):  # addCount: s >= sizeCtl
            table = _transfer(table)
            n = len(table)
    return [k for b in table for _, k in b]


def _transfer(table: List[list]) -> List[list]:
    """ConcurrentHashMap.transfer of every bin into a table twice as large."""
    n = len(table)
    out: List[list] = [[] for _ in range(2 * n)]
    for i, nodes in enumerate(table):
        if not nodes:
            continue
        run_bit, last_run = nodes[0][0] & n, 0
        for j in range(1, len(nodes)):
            b = nodes[j][0] & n
            if b != run_bit:
                run_bit, last_run = b, j
        lo, hi = ([], nodes[last_run:]) if run_bit else (nodes[last_run:], [])
        for node in nodes[:last_run]:   # each one pushed in front: these come out reversed
            if node[0] & n:
                hi = [node] + hi
            else:
                lo = [node] + lo
        out[i], out[i + n] = lo, hi
    return out


def hashmap_order(keys, hash_of=_ns_hash) -> list:
    """The order a java.util.HashMap iterates keys inserted in this order (none removed): by bin at
    its final size (16, doubled when it holds more than 3/4), insertion order within a bin (its
    resize keeps that order)."""
    keys = list(keys)
    cap = capacity(len(keys))
    return sorted(keys, key=lambda k: _spread(hash_of(k)) & (cap - 1))


def predicate_hash(functor: str, arity: int, neg: bool, ns) -> int:
    """Jason's PredicateIndicator.hashCode (`~` in the functor of a strongly negated literal)."""
    t = (31 * arity * _ns_hash(ns)) & _M
    return (31 * t + string_hash("~" + functor if neg else functor)) & _M


_ns_orders: Dict[tuple, list] = {}


def namespace_order(namespaces) -> list:
    """The namespaces (None: the default one), given in the order the belief base made them, in the
    order Jason's ConcurrentHashMap of them iterates (DefaultBeliefBase.nameSpaces)."""
    key = tuple(namespaces)
    out = _ns_orders.get(key)
    if out is None:
        out = chm_order(key)
        if len(_ns_orders) < 1000:
            _ns_orders[key] = out
    return list(out)
