"""Jason's mutable collections: .set.*, .map.* and .queue.* (a set or map is a term that the
actions change in place, as in Jason; printed `{a,b}`, `{k->v}` and, for a queue, as Java prints it)."""
from __future__ import annotations

import functools
from typing import Dict, List

from ..semantics.reasoning_cycle import IAError
from ..semantics.unifier import each_unifier, unify
from ..syntax.terms import Term, Var, compare, list_items, make_list, term_str
from . import internal_action

_key = functools.cmp_to_key(compare)


class SetTerm(Term):
    """A set of terms in Jason's standard order (a TreeSet)."""
    __slots__ = ("items",)

    def __init__(self, items=()) -> None:
        self.items: List[Term] = []
        for t in items:
            self.add(t)

    def add(self, t: Term) -> None:
        if not any(compare(t, x) == 0 for x in self.items):
            self.items.append(t)
            self.items.sort(key=_key)

    def remove(self, t: Term) -> None:
        self.items = [x for x in self.items if compare(t, x) != 0]

    def __contains__(self, t: Term) -> bool:
        return any(compare(t, x) == 0 for x in self.items)

    def __repr__(self) -> str:
        return "{" + ",".join(term_str(x) for x in self.items) + "}"

    __str__ = __repr__


class MapTerm(Term):
    """Keys in Jason's standard order (a TreeMap), printed `{k->v,...}`."""
    __slots__ = ("pairs",)

    def __init__(self, pairs=()) -> None:
        self.pairs: List[list] = [list(p) for p in pairs]

    def _find(self, k: Term):
        for p in self.pairs:
            if compare(k, p[0]) == 0:
                return p
        return None

    def put(self, k: Term, v: Term) -> None:
        p = self._find(k)
        if p is not None:
            p[1] = v
            return
        self.pairs.append([k, v])
        self.pairs.sort(key=lambda p: _key(p[0]))

    def get(self, k: Term):
        p = self._find(k)
        return None if p is None else p[1]

    def remove(self, k: Term):
        p = self._find(k)
        if p is not None:
            self.pairs.remove(p)
            return p[1]
        return None

    def __repr__(self) -> str:
        return "{" + ",".join(term_str(k) + "->" + term_str(v) for k, v in self.pairs) + "}"

    __str__ = __repr__


class QueueTerm(Term):
    """A FIFO (Java's ArrayDeque) or a priority queue kept as Java's binary heap, so that it
    iterates and prints in the order Jason's PriorityBlockingQueue does."""
    __slots__ = ("items", "priority")

    def __init__(self, priority: bool = False) -> None:
        self.items: List[Term] = []
        self.priority = priority

    def offer(self, t: Term) -> None:
        q = self.items
        q.append(t)
        if self.priority:  # siftUp
            k = len(q) - 1
            while k > 0:
                parent = (k - 1) >> 1
                if compare(t, q[parent]) >= 0:
                    break
                q[k] = q[parent]
                k = parent
            q[k] = t

    def poll(self):
        q = self.items
        if not q:
            return None
        if not self.priority:
            return q.pop(0)
        head, last = q[0], q.pop()
        if q:  # siftDown of the last element from the root
            n, k = len(q), 0
            while (k << 1) + 1 < n:
                c = (k << 1) + 1
                if c + 1 < n and compare(q[c], q[c + 1]) > 0:
                    c += 1
                if compare(last, q[c]) <= 0:
                    break
                q[k] = q[c]
                k = c
            q[k] = last
        return head

    def __repr__(self) -> str:
        return "[" + ", ".join(term_str(x) for x in self.items) + "]"

    __str__ = __repr__


def _get(args, cls, what: str):
    if not args or type(args[0]) is not cls:
        raise IAError(f"the first argument must be a {what}, not {args[0] if args else 'nothing'}",
                      "wrong_arguments")
    return args[0]


def _elements(t: Term) -> List[Term]:
    """A list's, set's or queue's elements (Jason takes any collection where one is expected)."""
    items = list_items(t)
    if items is not None:
        return items
    if type(t) is SetTerm or type(t) is QueueTerm:
        return list(t.items)
    raise IAError(f"{t} is not a collection", "wrong_arguments")


# -- sets ------------------------------------------------------------------------------------------
@internal_action(".set.create")
def set_create(ag, args, u):
    return type(args[0]) is Var and unify(args[0], SetTerm(), u)


@internal_action(".set.add")
def set_add(ag, args, u):
    _get(args, SetTerm, "set").add(args[1])
    return True


@internal_action(".set.add_all")
def set_add_all(ag, args, u):
    s = _get(args, SetTerm, "set")
    for t in _elements(args[1]):
        s.add(t)
    return True


@internal_action(".set.remove")
def set_remove(ag, args, u):
    _get(args, SetTerm, "set").remove(args[1])
    return True


@internal_action(".set.clear")
def set_clear(ag, args, u):
    _get(args, SetTerm, "set").items.clear()
    return True


@internal_action(".set.copy")
def set_copy(ag, args, u):
    return unify(SetTerm(_get(args, SetTerm, "set").items), args[1], u)


@internal_action(".set.union")
def set_union(ag, args, u):
    return set_add_all(ag, args, u)


@internal_action(".set.intersection")
def set_intersection(ag, args, u):
    s = _get(args, SetTerm, "set")
    other = SetTerm(_elements(args[1]))
    s.items = [x for x in s.items if x in other]
    return True


@internal_action(".set.difference")
def set_difference(ag, args, u):
    s = _get(args, SetTerm, "set")
    other = SetTerm(_elements(args[1]))
    s.items = [x for x in s.items if x not in other]
    return True


@internal_action(".set.to_list")
def set_to_list(ag, args, u):
    return unify(args[1], make_list(_get(args, SetTerm, "set").items), u)


# -- maps ------------------------------------------------------------------------------------------
@internal_action(".map.create")
def map_create(ag, args, u):
    return type(args[0]) is Var and unify(args[0], MapTerm(), u)


@internal_action(".map.put")
def map_put(ag, args, u):
    _get(args, MapTerm, "map").put(args[1], args[2])
    return True


@internal_action(".map.get")
def map_get(ag, args, u):
    v = _get(args, MapTerm, "map").get(args[1])
    if v is None:
        return len(args) == 4 and unify(args[2], args[3], u)
    return unify(args[2], v, u)


@internal_action(".map.remove")
def map_remove(ag, args, u):
    v = _get(args, MapTerm, "map").remove(args[1])
    return v is not None and unify(args[2], v, u)


@internal_action(".map.key")
def map_key(ag, args, u):
    return each_unifier(args[1], [k for k, _ in _get(args, MapTerm, "map").pairs], u)


@internal_action(".map.value")
def map_value(ag, args, u):
    return each_unifier(args[1], [v for _, v in _get(args, MapTerm, "map").pairs], u)


@internal_action(".map.clear")
def map_clear(ag, args, u):
    _get(args, MapTerm, "map").pairs.clear()
    return True


@internal_action(".map.copy")
def map_copy(ag, args, u):
    return unify(MapTerm(_get(args, MapTerm, "map").pairs), args[1], u)


# -- queues ----------------------------------------------------------------------------------------
@internal_action(".queue.create")
def queue_create(ag, args, u):
    priority = len(args) > 1 and str(args[1]) == "priority"
    return type(args[0]) is Var and unify(args[0], QueueTerm(priority), u)


@internal_action(".queue.add")
def queue_add(ag, args, u):
    _get(args, QueueTerm, "queue").offer(args[1])
    return True


@internal_action(".queue.add_all")
def queue_add_all(ag, args, u):
    q = _get(args, QueueTerm, "queue")
    for t in _elements(args[1]):
        q.offer(t)
    return True


@internal_action(".queue.head")
def queue_head(ag, args, u):
    q = _get(args, QueueTerm, "queue")
    return bool(q.items) and unify(args[1], q.items[0], u)


@internal_action(".queue.remove")
def queue_remove(ag, args, u):
    t = _get(args, QueueTerm, "queue").poll()
    return t is not None and unify(args[1], t, u)


@internal_action(".queue.clear")
def queue_clear(ag, args, u):
    _get(args, QueueTerm, "queue").items.clear()
    return True


@internal_action(".queue.copy")
def queue_copy(ag, args, u):
    src = _get(args, QueueTerm, "queue")
    q = QueueTerm(src.priority)
    for t in src.items:
        q.offer(t)
    return unify(args[1], q, u)


@internal_action(".queue.to_list")
def queue_to_list(ag, args, u):
    return unify(args[1], make_list(_get(args, QueueTerm, "queue").items), u)


def size(t: Term):
    """Elements in a set, map or queue (for .length), None for anything else."""
    if type(t) is SetTerm or type(t) is QueueTerm:
        return len(t.items)
    if type(t) is MapTerm:
        return len(t.pairs)
    return None


_ = Dict
