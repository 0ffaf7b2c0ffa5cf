"""The wire format of an agent's String topics: ground AgentSpeak literals, read by the interpreter's parser.

SAVI gives the agent its perceptions and takes its actions as literal text, and Jason reads them
with `ASSyntax.parseLiteral`. Every program that reads or writes that text (sensor nodes, action
translators, simulators, replays, reports) uses this module, so there is one reader and it is the
reasoner's own:

* `parse_literal(text)`: one ground literal (an `actions` or `postPoint` message);
* `parse_line(text)`: a perception line, ground literals separated by whitespace (whitespace
  inside a literal's arguments or strings does not separate: `postPoint(post3, post2)` is one);
* `check_ground(term)`: what nodes accept: no variables, no expressions still to evaluate, no
  internal actions or plan terms; the error names what is wrong;
* `literal(functor, *args)`, `atom`, `number`, `string`, `line`: the text nodes write, made of
  terms that print (as Jason prints) to text that reads back as the same terms.

Jason prints strings without escaping them and reads back only `\\"` and `\\n`, so a string with a
quote, a backslash or a line break cannot make the round trip; `string` refuses it rather than
send text the reasoner would read as something else. For the same reason a number must be finite
(Jason prints NaN, which reads back as a variable).
"""
from __future__ import annotations

import math
import re
from typing import Iterable, Tuple, Union

from .syntax.lexer import AslSyntaxError
from .syntax.parser import KEYWORDS, PLAIN_NAME, Parser
from .syntax.terms import Arith, Cons, Log, NIL, Num, PlanTerm, Rel, Str, Struct, Term, Var

__all__ = ["WireError", "parse_literal", "parse_line", "parse_atom", "check_ground", "is_atom_name",
           "atom", "number", "string", "literal", "line", "atom_arg", "Struct", "Num", "Str"]

# What the parser reads back as a plain atom: a plain name that is not one of the grammar's words
_ATOM_NAME = re.compile(PLAIN_NAME + r"\Z")
_ANONYMOUS = re.compile(r"_\d+\Z")   # how the parser names each `_`

Arg = Union[Term, str, int, float]


class WireError(ValueError):
    """Text that is not what the topic carries; str() names the text and what is wrong with it."""


# -- reading ------------------------------------------------------------------------------------

def parse_literal(text: str) -> Struct:
    """Exactly one ground literal, as Jason's parseLiteral reads it."""
    plain = _plain_line(text)
    if plain is not None and len(plain) == 1:
        return plain[0]
    p = _parser(text)
    lit = _next_literal(p, text)
    if p.peek().kind != "eof":
        raise _syntax(text, p.peek().pos, f"unexpected '{p.peek().text}' after the literal")
    return lit


def parse_line(text: str) -> Tuple[Struct, ...]:
    """The ground literals of a perception line, in order; an empty or blank line has none."""
    plain = _plain_line(text)
    return plain if plain is not None else _parsed_line(text)


def _parsed_line(text: str) -> Tuple[Struct, ...]:
    """parse_line by the interpreter's parser, for any line."""
    p = _parser(text)
    out = []
    end = -1
    while p.peek().kind != "eof":
        if p.peek().pos == end:
            raise _syntax(text, end, "literals must be separated by whitespace")
        out.append(_next_literal(p, text))
        end = p.toks[p.i - 1].end
    return tuple(out)


def parse_atom(text: str) -> str:
    """A bare name such as a post (`post4`); a quoted string (`"post4"`) counts too."""
    p = _parser(text)
    try:
        term = p.term()
    except (AslSyntaxError, RecursionError) as exc:
        raise _wrap(text, exc) from None
    if p.peek().kind != "eof":
        raise _syntax(text, p.peek().pos, f"unexpected '{p.peek().text}' after the name")
    if type(term) is Str:
        return term.val
    if type(term) is Struct and term.is_atom() and not term.functor.startswith("."):
        return term.functor
    raise WireError(f"{text!r} is not a name (an atom or a string): it reads as {_describe(term)}")


def check_ground(term: Term, text: str = "") -> Term:
    """`term` if nodes may accept it (fully instantiated, nothing left to evaluate); WireError if not."""
    problem = _not_ground(term)
    if problem is not None:
        raise WireError(f"{text or str(term)!r} is not a ground literal: it has {problem}")
    return term


def atom_arg(lit: Struct, i: int) -> str:
    """Argument i (from 0) of `lit` as a name: an atom, or a string's text."""
    if i >= len(lit.args):
        raise WireError(f"'{lit}' needs at least {i + 1} argument(s)")
    a = lit.args[i]
    if type(a) is Str:
        return a.val
    if type(a) is Struct and a.is_atom():
        return a.functor
    raise WireError(f"'{lit}': argument {i + 1} must be an atom, not {_describe(a)}")


# -- writing ------------------------------------------------------------------------------------

def is_atom_name(name: str) -> bool:
    """Whether `name` is written as a bare atom that reads back as that atom (`post4`, not `Lab`, `post 1`)."""
    return isinstance(name, str) and bool(_ATOM_NAME.match(name)) and name not in KEYWORDS


def atom(name: str) -> Struct:
    if not is_atom_name(name):
        raise WireError(f"{name!r} is not an AgentSpeak atom (a lower-case letter, then letters, digits or _; "
                        f"not a keyword): {_why_not_atom(name)}")
    return Struct(name)


def number(value: Union[int, float]) -> Num:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise WireError(f"{value!r} is not a number")
    if not math.isfinite(value):
        raise WireError(f"{value!r} cannot travel: Jason prints it as {Num(value)}, which reads back as a variable")
    return Num(value)


def string(value: str) -> Str:
    bad = next((c for c in value if c in '"\\\n\r'), None)
    if bad is not None:
        raise WireError(f"the string {value!r} cannot travel: Jason prints strings unescaped, so a {bad!r} in "
                        "one would not read back")
    return Str(value)


def literal(functor: str, *args: Arg) -> Struct:
    """A ground literal: str arguments become atoms (`literal('postPoint', 'post3', 'post2')`),
    numbers numbers; use `string()` for a quoted string. str() of it is its wire text."""
    atom(functor)
    return Struct(functor, tuple(_arg(a) for a in args))


def line(literals: Iterable[Union[Struct, str]]) -> str:
    """The perception line of these literals (Struct or their text)."""
    return " ".join(str(lit) for lit in literals)


# -- internals ----------------------------------------------------------------------------------

# The lines sensors send most: names with atom or number arguments (`go(12)`, `postPoint(post3, post2)`,
# `battery(0.85)`). They are read without the parser's tokens (a fifth of its time, and a new
# number is a new text every cycle); the terms are the ones the parser makes (test_wire checks that).
# Anything else (strings, lists, annotations, expressions, comments, keywords) goes to the parser.
_WS = "[ \t\r\n\f\v]"   # the lexer's whitespace, not str.isspace's
_NAME = "[a-z][A-Za-z0-9_]*"
_NUMBER = "-?[0-9]+(?:\\.[0-9]+)?(?:[eE][+-]?[0-9]+)?"
_ARG = f"(?:{_NAME}|{_NUMBER})"
_PLAIN_LITERAL = f"{_NAME}(?:\\({_WS}*{_ARG}(?:{_WS}*,{_WS}*{_ARG})*{_WS}*\\))?"
_PLAIN_LINE = re.compile(f"{_WS}*(?:{_PLAIN_LITERAL}(?:{_WS}+{_PLAIN_LITERAL})*)?{_WS}*\\Z")
_PLAIN_PIECE = re.compile(f"({_NAME})(?:\\({_WS}*([^)]*?){_WS}*\\))?")
_ARG_SEPARATOR = re.compile(f"{_WS}*,{_WS}*")


def _plain_line(text: str):
    """The literals of a line that has only plain ones, else None (the parser reads it)."""
    if type(text) is not str or not _PLAIN_LINE.match(text):
        return None
    out = []
    for m in _PLAIN_PIECE.finditer(text):
        functor, inside = m.group(1), m.group(2)
        if functor in KEYWORDS:
            return None
        args: Tuple[Term, ...] = ()
        if inside is not None:
            parts = []
            for a in _ARG_SEPARATOR.split(inside):
                if a[0] in "-0123456789":
                    parts.append(Num(float(a)))
                elif a in KEYWORDS:
                    return None
                else:
                    parts.append(Struct(a))
            args = tuple(parts)
        out.append(Struct(functor, args))
    return tuple(out)


def _parser(text: str) -> Parser:
    if not isinstance(text, str):
        raise WireError(f"{text!r} is not text")
    try:
        return Parser(text, "<wire>")
    except AslSyntaxError as exc:
        raise _wrap(text, exc) from None


def _next_literal(p: Parser, text: str) -> Struct:
    start = p.peek()
    if start.kind == "eof":
        raise _syntax(text, start.pos, "expected a literal, found the end")
    try:
        lit = p.literal()
    except (AslSyntaxError, RecursionError) as exc:
        raise _wrap(text, exc) from None
    piece = text[start.pos:p.toks[p.i - 1].end]
    where = repr(piece) if piece == text.strip() else f"{text!r}: {piece!r}"
    if type(lit) is not Struct:
        raise WireError(f"{where} is not a literal: it reads as {_describe(lit)}")
    if lit.functor.startswith("."):
        raise WireError(f"{where} is not a literal: it is the internal action {lit.functor}")
    problem = _not_ground(lit)
    if problem is not None:
        raise WireError(f"{where} is not a ground literal: it has {problem}")
    return lit


def _syntax(text: str, pos: int, msg: str) -> WireError:
    return WireError(f"{text!r} does not parse: column {pos + 1}: {msg}")


def _wrap(text: str, exc: Exception) -> WireError:
    if isinstance(exc, RecursionError):
        return WireError(f"{text[:60]!r}... does not parse: nested too deeply")
    return WireError(f"{text!r} does not parse: column {exc.column}: {exc.message}")


def _not_ground(t: Term):
    """A description of the first thing in `t` that keeps it from being a ground value, or None."""
    tt = type(t)
    if tt is Var:
        return "an anonymous variable '_'" if _ANONYMOUS.match(t.name) else f"the variable {t.name}"
    if tt in (Num, Str) or t is NIL:
        return None
    if tt is Struct:
        if t.functor.startswith("."):
            return f"the internal action {t.functor}"
        for a in t.args + t.annots:
            p = _not_ground(a)
            if p is not None:
                return p
        return None
    if tt is Cons:
        while type(t) is Cons:
            p = _not_ground(t.head)
            if p is not None:
                return p
            t = t.tail
        return _not_ground(t)
    return _describe(t)


def _describe(t: Term) -> str:
    tt = type(t)
    if tt is Var:
        return "an anonymous variable '_'" if _ANONYMOUS.match(t.name) else f"the variable {t.name}"
    if tt is Arith:
        return f"the expression {t}, not a value"
    if tt in (Rel, Log):
        return f"the formula {t}, not a value"
    if tt is PlanTerm:
        return f"the plan term {t}"
    if tt is Num:
        return f"the number {t}"
    if tt is Str:
        return f"the string {t}"
    if tt is Cons or t is NIL:
        return f"the list {t}"
    return f"'{t}'"


def _why_not_atom(name) -> str:
    if not isinstance(name, str):
        return f"it is a {type(name).__name__}"
    if not name:
        return "it is empty"
    if name in KEYWORDS:
        return "it is a keyword of the language"
    if name[0] in "ABCDEFGHIJKLMNOPQRSTUVWXYZ_":
        return "an upper-case or _ start makes it a variable to the agent"
    if any(c.isspace() for c in name):
        return "a space would split it in two on a perception line"
    bad = next((c for c in name if not (c.isascii() and (c.isalnum() or c == "_"))), None)
    if bad is not None:
        return f"{bad!r} is not allowed in an atom"
    return "it must start with a lower-case letter"


def _arg(a: Arg) -> Term:
    if isinstance(a, Term):
        problem = _not_ground(a)
        if problem is not None:
            raise WireError(f"argument {a} is not ground: it has {problem}")
        return a
    if isinstance(a, str):
        return atom(a)
    return number(a)
