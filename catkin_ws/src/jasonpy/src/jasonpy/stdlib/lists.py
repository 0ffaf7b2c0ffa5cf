"""List and aggregation internal actions: .findall .setof .count .member .length .concat .nth .sort ..."""
from __future__ import annotations

import functools
import re

from ..semantics.logic import solve
from ..semantics.reasoning_cycle import IAError
from ..semantics.unifier import capply, unify
from ..syntax.terms import NIL, Num, Str, Var, compare, list_items, make_list
from . import internal_action
from .containers import QueueTerm, SetTerm, size

_key = functools.cmp_to_key(compare)


def _items(t, what="list"):
    items = list_items(t)
    if items is None:
        raise IAError(f"{t} is not a {what}", "wrong_arguments")
    return items


def _dedup_sorted(items):
    out = []
    for x in sorted(items, key=_key):
        if not out or compare(out[-1], x) != 0:
            out.append(x)
    return out


@internal_action(".findall")
def findall(ag, args, u):
    templ, query, out = args
    res = [capply(templ, s) for s in solve(query, ag, dict(u))]
    return unify(out, make_list(res), u)


@internal_action(".setof")
def setof(ag, args, u):
    templ, query, out = args
    res = [capply(templ, s) for s in solve(query, ag, dict(u))]
    return unify(out, make_list(_dedup_sorted(res)), u)


@internal_action(".count")
def count(ag, args, u):
    n = sum(1 for _ in solve(args[0], ag, dict(u)))
    return unify(args[1], Num(n), u)


@internal_action(".member")
def member(ag, args, u):
    elem, lst = args
    for x in (lst.items if type(lst) in (SetTerm, QueueTerm) else _items(lst)):
        u2 = dict(u)
        if unify(elem, x, u2):
            yield u2


@internal_action(".length")
def length(ag, args, u):
    t = args[0]
    n = len(t.val) if type(t) is Str else size(t)
    if n is None:
        n = len(_items(t))
    return unify(args[1], Num(n), u)


@internal_action(".concat")
def concat(ag, args, u):
    *ins, out = args
    if not ins:
        raise IAError(".concat needs at least one argument and a result", "wrong_arguments")
    if list_items(ins[0]) is None:
        # Jason: anything but a list first makes a string of the plain text of every argument
        from .strings import plain
        if type(out) is not Str and type(out) is not Var:
            out = Str(str(out))
        return unify(Str("".join(plain(a) for a in ins)), out, u)
    res = []
    for a in ins:
        res.extend(_items(a))
    return unify(out, make_list(res), u)


@internal_action(".nth")
def nth(ag, args, u):
    idx, lst, elem = args
    items = [Str(c) for c in lst.val] if type(lst) is Str else _items(lst)
    if type(idx) is Num:
        i = int(idx.val)
        if i < 0 or i >= len(items):
            raise IAError(f"nth: index {i} is out of bounds ({len(items)})")
        return unify(elem, items[i], u)
    return _nth_all(idx, items, elem, u)


def _nth_all(idx, items, elem, u):
    for i, x in enumerate(items):
        u2 = dict(u)
        if unify(elem, x, u2) and unify(idx, Num(i), u2):
            yield u2


@internal_action(".sort")
def sort(ag, args, u):
    return unify(args[1], make_list(sorted(_items(args[0]), key=_key)), u)


@internal_action(".min")
def min_(ag, args, u):
    items = _items(args[0])
    if not items:
        return False
    return unify(args[1], min(items, key=_key), u)


@internal_action(".max")
def max_(ag, args, u):
    items = _items(args[0])
    if not items:
        return False
    best = items[0]
    for x in items[1:]:
        if compare(x, best) > 0:
            best = x
    return unify(args[1], best, u)


@internal_action(".reverse")
def reverse(ag, args, u):
    if type(args[0]) is Str:
        return unify(args[1], Str(args[0].val[::-1]), u)
    return unify(args[1], make_list(list(reversed(_items(args[0])))), u)


@internal_action(".delete")
def delete(ag, args, u):
    if len(args) not in (3, 4):
        raise IAError(".delete needs 3 or 4 arguments", "wrong_arguments")
    if type(args[0]) is Num:
        start = int(args[0].val)
        end, rest = start + 1, args[1:]
        if len(args) == 4 and type(args[1]) is Num:
            end, rest = int(args[1].val), args[2:]
        src, out = rest[0], rest[1]
        if type(src) is Str:
            s = src.val
            return unify(out, Str(s[:start] + s[end:]) if 0 <= start <= end <= len(s) else src, u)
        if list_items(src) is not None:
            items = list_items(src)
            return unify(out, make_list([x for k, x in enumerate(items) if k < start or k >= end]), u)
    what, lst, out = args[0], args[1], args[2]
    if type(what) is Str:
        # Jason: a string is a regular expression taken out of the other argument's text
        text = lst.val if type(lst) is Str else str(lst)
        return unify(out, Str(re.sub(what.val, "", text)), u)
    if list_items(lst) is None:
        raise IAError(f"incorrect use of .delete: {lst} is not a list", "wrong_arguments")
    return unify(out, make_list(_delete_matches(what, _items(lst), u)), u)


def _delete_matches(what, items, u):
    # Jason's loop keeps the bindings of the first match, so `f(_)` then deletes only f(1)s
    state = dict(u)
    first = True
    keep = []
    for x in items:
        trial = dict(state)
        if unify(what, x, trial):
            if first:
                state, first = trial, False
        else:
            keep.append(x)
    return keep


@internal_action(".union")
def union(ag, args, u):
    return unify(args[2], make_list(_dedup_sorted(_items(args[0]) + _items(args[1]))), u)


@internal_action(".intersection")
def intersection(ag, args, u):
    b = _items(args[1])
    res = [x for x in _items(args[0]) if x in b]
    return unify(args[2], make_list(_dedup_sorted(res)), u)


@internal_action(".difference")
def difference(ag, args, u):
    b = _items(args[1])
    res = [x for x in _items(args[0]) if x not in b]
    return unify(args[2], make_list(_dedup_sorted(res)), u)


@internal_action(".sublist")
def sublist(ag, args, u):
    sub, lst = args
    items = _items(lst)
    # Jason's order: every non-empty prefix of each suffix, longest first, and [] once at the end
    for i in range(len(items)):
        for j in range(len(items), i, -1):
            u2 = dict(u)
            if unify(sub, make_list(items[i:j]), u2):
                yield u2
    u2 = dict(u)
    if unify(sub, NIL, u2):
        yield u2


@internal_action(".prefix")
def prefix(ag, args, u):
    pre, lst = args
    items = _items(lst)
    for j in range(len(items), -1, -1):
        u2 = dict(u)
        if unify(pre, make_list(items[:j]), u2):
            yield u2


@internal_action(".suffix")
def suffix(ag, args, u):
    suf, lst = args
    items = _items(lst)
    for i in range(len(items) + 1):
        u2 = dict(u)
        if unify(suf, make_list(items[i:]), u2):
            yield u2


@internal_action(".empty")
def empty(ag, args, u):
    t = args[0]
    return t is NIL or (type(t) is Str and t.val == "")
