"""The rest of Jason's arithmetic functions (jason.functions): trigonometry, statistics, .count."""
from __future__ import annotations

import math
import time

from ..semantics.logic import solve
from ..syntax.terms import Num, Term, list_items
from .arith import _n
from ..semantics.unifier import ARITH_FUNCS


def _numbers(t: Term):
    """The numbers of a list, the others skipped (as Jason's average, std_dev, max do)."""
    items = list_items(t)
    if items is None:
        raise TypeError(f"{t} is not a list")
    return [x.val for x in items if type(x) is Num]


def _average(t):
    xs = _numbers(t)
    return sum(xs) / len(xs) if xs else math.nan


def _median(t):
    items = list_items(t)
    if items is None or not items or any(type(x) is not Num for x in items):
        raise ValueError(f"no median of {t}")
    xs = sorted(x.val for x in items)
    mid = len(xs) // 2
    return xs[mid] if len(xs) % 2 else (xs[mid - 1] + xs[mid]) / 2


def _std_dev(t):
    xs = _numbers(t)
    if len(xs) < 2:
        return math.nan
    mean = sum(xs) / len(xs)
    return math.sqrt(sum((x - mean) ** 2 for x in xs) / (len(xs) - 1))


def _list_max(t):
    # Jason starts from Double.MIN_VALUE (the smallest positive double), not from -infinity
    return max([5e-324] + _numbers(t))


def _list_min(t):
    return min([math.inf] + _numbers(t))


def _count(ag, formula):
    return float(sum(1 for _ in solve(formula, ag, {})))


_count.over_beliefs = True

ARITH_FUNCS.update({
    ("math.sin", 1): lambda a: math.sin(_n(a)),
    ("math.cos", 1): lambda a: math.cos(_n(a)),
    ("math.tan", 1): lambda a: math.tan(_n(a)),
    ("math.asin", 1): lambda a: math.asin(_n(a)),
    ("math.acos", 1): lambda a: math.acos(_n(a)),
    ("math.atan", 1): lambda a: math.atan(_n(a)),
    ("math.e", 0): lambda: math.e,
    ("math.average", 1): _average,
    ("math.mean", 1): _average,
    ("math.median", 1): _median,
    ("math.std_dev", 1): _std_dev,
    ("math.max", 1): _list_max,
    ("math.min", 1): _list_min,
    ("system.time", 0): lambda: float(int(time.time() * 1000)),
    (".count", 1): _count,
})
