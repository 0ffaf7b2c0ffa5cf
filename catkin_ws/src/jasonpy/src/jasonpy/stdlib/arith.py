"""Arithmetic functions usable inside expressions: math.abs/max/min/sqrt/floor/ceil/round/sum, .length."""
from __future__ import annotations

import math
import random as _random

from ..semantics.unifier import ARITH_FUNCS
from ..syntax.terms import Num, Str, Term, list_items


def _n(t: Term) -> float:
    if type(t) is not Num:
        raise TypeError(f"{t} is not a number")
    return t.val


def _round(t):
    x = _n(t)
    return float(math.floor(x + 0.5))


def _length(t):
    if type(t) is Str:
        return float(len(t.val))
    items = list_items(t)
    if items is None:
        raise TypeError(f"{t} is not a list")
    return float(len(items))


def _sum(t):
    items = list_items(t)
    if items is None:
        raise TypeError(f"{t} is not a list")
    return float(sum(_n(x) for x in items))


ARITH_FUNCS.update({
    ("math.abs", 1): lambda a: abs(_n(a)),
    ("math.max", 2): lambda a, b: max(_n(a), _n(b)),
    ("math.min", 2): lambda a, b: min(_n(a), _n(b)),
    ("math.sqrt", 1): lambda a: math.sqrt(_n(a)),
    ("math.floor", 1): lambda a: float(math.floor(_n(a))),
    ("math.ceil", 1): lambda a: float(math.ceil(_n(a))),
    ("math.round", 1): _round,
    ("math.log", 1): lambda a: math.log(_n(a)),
    ("math.random", 0): lambda: _random.random(),
    ("math.random", 1): lambda a: _random.random() * _n(a),
    ("math.sum", 1): _sum,
    (".length", 1): _length,
})
ARITH_FUNCS[("math.pi", 0)] = lambda: math.pi
