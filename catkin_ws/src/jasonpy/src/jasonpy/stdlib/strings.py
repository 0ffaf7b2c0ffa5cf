"""Jason's string library: .substring .upper_case .lower_case .replace, and the plain text of a term."""
from __future__ import annotations

import re

from ..semantics.reasoning_cycle import IAError
from ..semantics.unifier import unify
from ..syntax.terms import Num, Str, Struct, Term, Var
from . import internal_action


def plain(t: Term) -> str:
    """A string's characters, or the term as Jason prints it (quotes of a quoted atom dropped)."""
    if type(t) is Str:
        return t.val
    s = str(t)
    if type(t) is Struct and not t.args and len(s) > 1 and s[0] == "'" and s[-1] == "'":
        return s[1:-1]
    return s


def _text(t: Term) -> str:
    # Jason's upper_case/substring read a string's characters and any other term's printed form
    return t.val if type(t) is Str else str(t)


def _int(t: Term, what: str) -> int:
    if type(t) is not Num:
        raise IAError(f"{what}: {t} is not a number", "wrong_arguments")
    return int(t.val)


@internal_action(".substring")
def substring(ag, args, u):
    """`.substring(S, T)`: S occurs in T; `.substring(S, T, Pos[, End])` by position or extraction."""
    if len(args) < 2:
        raise IAError(".substring needs at least two arguments", "wrong_arguments")
    s0, s1 = _text(args[0]), _text(args[1])
    if len(args) == 2:
        return s0 in s1
    pos = args[2]
    if pos.is_ground() and type(pos) is Num and type(args[0]) is Var:
        return unify(args[0], Str(_slice(s1, pos, args)), u)
    if pos.is_ground() and type(pos) is Num and type(args[1]) is Var:
        return unify(args[1], Str(_slice(s0, pos, args)), u)
    return _occurrences(s0, s1, args, u)


def _slice(s: str, pos: Term, args) -> str:
    start = int(pos.val)
    end = int(args[3].val) if len(args) == 4 and type(args[3]) is Num else len(s)
    if not 0 <= start <= end <= len(s):
        raise IAError(f".substring: range {start}..{end} is outside \"{s}\"")
    return s[start:end]


def _occurrences(s0: str, s1: str, args, u):
    pos = 0
    while pos < len(s1):
        pos = s1.find(s0, pos)
        if pos < 0:
            return
        u2 = dict(u)
        pos += 1
        if unify(args[2], Num(pos - 1), u2) and (
                len(args) < 4 or unify(args[3], Num(pos - 2 + len(s0)), u2)):
            yield u2


@internal_action(".upper_case")
def upper_case(ag, args, u):
    return unify(Str(_text(args[0]).upper()), args[1], u)


@internal_action(".lower_case")
def lower_case(ag, args, u):
    return unify(Str(_text(args[0]).lower()), args[1], u)


@internal_action(".replace")
def replace(ag, args, u):
    """`.replace(S, Regex, By, R)`: Java's replaceAll (`$1` groups written `\\1` for Python)."""
    if len(args) != 4 or type(args[1]) is not Str or type(args[2]) is not Str:
        raise IAError(".replace needs a term, two strings and a result", "wrong_arguments")
    try:
        by = re.sub(r"\$(\d)", r"\\\1", args[2].val)
        out = re.sub(args[1].val, by, _text(args[0]))
    except re.error as e:
        raise IAError(f".replace: bad expression {args[1]}: {e}", "wrong_arguments")
    return unify(Str(out), args[3], u)
