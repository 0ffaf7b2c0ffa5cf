"""Tokeniser for Jason's AgentSpeak: atoms, variables, numbers, strings, internal-action names, operators."""
from __future__ import annotations

from typing import List, NamedTuple


class AslSyntaxError(Exception):
    """A syntax error, reported as `file:line:column: message`."""

    def __init__(self, message: str, file: str = "<text>", line: int = 1, column: int = 1) -> None:
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        super().__init__(f"{file}:{line}:{column}: {message}")


class Token(NamedTuple):
    kind: str   # 'atom' 'var' 'num' 'str' 'ia' 'op' 'eof'
    text: str
    pos: int
    end: int


_OPS = ("\\==", "=..", ":-", "<-", "::", "**", "<=", ">=", "==", "!!",
        ":", ".", ",", ";", "(", ")", "[", "]", "{", "}", "|", "&", "~", "!", "?", "@",
        "+", "-", "*", "/", "<", ">", "=", "^")


# Jason's grammar is ASCII: CHAR is [a-zA-Z0-9_], an atom starts with [a-z], a variable with [A-Z_]
_LOWER = frozenset("abcdefghijklmnopqrstuvwxyz")
_UPPER = frozenset("ABCDEFGHIJKLMNOPQRSTUVWXYZ")
_DIGITS = frozenset("0123456789")
_LETTERS = _LOWER | _UPPER
_ID = _LETTERS | _DIGITS | {"_"}
# After a backslash in a string (anything else is a lexical error in Jason); octal digits too
_STRING_ESCAPES = frozenset("ntbrf\\'\"01234567")


def _is_id(c: str) -> bool:
    return c in _ID


def _is_digit(c: str) -> bool:
    return c in _DIGITS


def _is_lower(c: str) -> bool:
    return c in _LOWER


def jason_string_value(body: str) -> str:
    """A string token's value as Jason's parser makes it: only `\\n` and `\\"` are unescaped."""
    return body.replace("\\n", "\n").replace('\\"', '"')


def tokenize(text: str, file: str = "<text>") -> List[Token]:
    toks: List[Token] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c in " \t\r\n\f\v":
            i += 1
            continue
        if c == "/" and i + 1 < n and text[i + 1] == "/":
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        if c == "/" and i + 1 < n and text[i + 1] == "*":
            j = text.find("*/", i + 2)
            if j < 0:
                raise error_at(text, i, "unterminated comment", file)
            i = j + 2
            continue
        start = i
        # Jason's NUMBER: 12, 1.5, .5, 1.5e3, 1e-3 (not `5.`: that is 5 and the end of a clause)
        if _is_digit(c) or (c == "." and i + 1 < n and _is_digit(text[i + 1])):
            while i < n and _is_digit(text[i]):
                i += 1
            if i + 1 < n and text[i] == "." and _is_digit(text[i + 1]):
                i += 1
                while i < n and _is_digit(text[i]):
                    i += 1
            if i < n and text[i] in "eE":
                j = i + 1
                if j < n and text[j] in "+-":
                    j += 1
                if j < n and _is_digit(text[j]):
                    i = j
                    while i < n and _is_digit(text[i]):
                        i += 1
            toks.append(Token("num", text[start:i], start, i))
            continue
        if c in _LOWER or c in _UPPER or c == "_":
            while i < n and _is_id(text[i]):
                i += 1
            # dotted names (math.abs, .my_name inside them) are one atom when the dot is glued
            if _is_lower(c):
                while i + 1 < n and text[i] == "." and _is_lower(text[i + 1]):
                    i += 1
                    while i < n and _is_id(text[i]):
                        i += 1
            kind = "atom" if _is_lower(c) else "var"
            toks.append(Token(kind, text[start:i], start, i))
            continue
        if c == '"':
            i += 1
            while i < n and text[i] != '"':
                if text[i] == "\\":
                    if i + 1 >= n or text[i + 1] not in _STRING_ESCAPES:
                        raise error_at(text, i, "bad escape in a string: Jason knows \\n \\t \\b \\r \\f "
                                                "\\\\ \\' \\\" and octal \\NNN", file)
                    i += 2
                    continue
                if text[i] in "\r\n":
                    raise error_at(text, start, "unterminated string", file)
                i += 1
            if i >= n:
                raise error_at(text, start, "unterminated string", file)
            i += 1
            toks.append(Token("str", jason_string_value(text[start + 1:i - 1]), start, i))
            continue
        if c == "'":
            # Jason keeps the quotes in the functor: 'Lab' is the atom 'Lab', not a, nor the variable Lab
            j = text.find("'", i + 1)
            if j < 0:
                raise error_at(text, start, "unterminated quoted atom", file)
            toks.append(Token("atom", text[i:j + 1], start, j + 1))
            i = j + 1
            continue
        if c == "." and i + 1 < n and _is_lower(text[i + 1]) and \
                (not toks or toks[-1].end != i or toks[-1].kind == "op"):
            i += 1
            while i < n and (_is_id(text[i]) or (text[i] == "." and i + 1 < n and text[i + 1] in _LETTERS)):
                i += 1
            toks.append(Token("ia", text[start:i], start, i))
            continue
        for op in _OPS:
            if text.startswith(op, i):
                toks.append(Token("op", op, i, i + len(op)))
                i += len(op)
                break
        else:
            raise error_at(text, i, f"unexpected character {c!r}", file)
    toks.append(Token("eof", "", n, n))
    return toks


def line_col(text: str, pos: int):
    line = text.count("\n", 0, pos) + 1
    col = pos - (text.rfind("\n", 0, pos) + 1) + 1
    return line, col


def error_at(text: str, pos: int, msg: str, file: str) -> AslSyntaxError:
    line, col = line_col(text, pos)
    return AslSyntaxError(msg, file, line, col)
