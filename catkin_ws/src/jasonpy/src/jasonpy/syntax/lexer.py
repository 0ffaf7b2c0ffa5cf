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


def _is_id(c: str) -> bool:
    return c.isalnum() or c == "_"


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
        if c.isdigit():
            while i < n and text[i].isdigit():
                i += 1
            if i + 1 < n and text[i] == "." and text[i + 1].isdigit():
                i += 1
                while i < n and text[i].isdigit():
                    i += 1
            if i < n and text[i] in "eE":
                j = i + 1
                if j < n and text[j] in "+-":
                    j += 1
                if j < n and text[j].isdigit():
                    i = j
                    while i < n and text[i].isdigit():
                        i += 1
            toks.append(Token("num", text[start:i], start, i))
            continue
        if c.isalpha() or c == "_":
            while i < n and _is_id(text[i]):
                i += 1
            # dotted names (math.abs, .my_name inside them) are one atom when the dot is glued
            if c.islower():
                while i + 1 < n and text[i] == "." and text[i + 1].isalpha() and text[i + 1].islower():
                    i += 1
                    while i < n and _is_id(text[i]):
                        i += 1
            kind = "var" if (c.isupper() or c == "_") else "atom"
            toks.append(Token(kind, text[start:i], start, i))
            continue
        if c == '"':
            i += 1
            buf = []
            while i < n and text[i] != '"':
                if text[i] == "\\" and i + 1 < n:
                    nx = text[i + 1]
                    buf.append({"n": "\n", "t": "\t", '"': '"', "\\": "\\"}.get(nx, "\\" + nx))
                    i += 2
                    continue
                if text[i] == "\n":
                    raise error_at(text, start, "unterminated string", file)
                buf.append(text[i])
                i += 1
            if i >= n:
                raise error_at(text, start, "unterminated string", file)
            i += 1
            toks.append(Token("str", "".join(buf), start, i))
            continue
        if c == "'":
            j = text.find("'", i + 1)
            if j < 0 or "\n" in text[i:j]:
                raise error_at(text, start, "unterminated quoted atom", file)
            toks.append(Token("atom", text[i + 1:j], start, j + 1))
            i = j + 1
            continue
        if c == "." and i + 1 < n and text[i + 1].isalpha() and text[i + 1].islower() and \
                (not toks or toks[-1].end != i or toks[-1].kind == "op"):
            i += 1
            while i < n and (_is_id(text[i]) or (text[i] == "." and i + 1 < n and text[i + 1].isalpha())):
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
