"""`check_asl PROGRAM.asl`: load an agent program as the reasoner will; exit 1 if it cannot.

Used by the launch files (`<param command=...>`) so a missing program or a syntax error stops roslaunch
with `file:line:column: message` before any node starts, as does a Jason internal action jasonpy
refuses by name (one needing a multi-agent runtime, JADE or a GUI: stdlib/refused.py); on success it
prints a one-line summary on stdout (the parameter's value) and, on stderr, a warning with
file:line:column for every internal action in no library (the program loads, but a plan step
running it fails and a context using it never holds).

With `--lint` it also reads the program against what its world offers (`--manifest FILE`, any number:
the actions the body accepts, the percepts and messages it is sent; jasonpy.manifest) and reports
each finding as `file:line:col: kind: message` (jasonpy.lint lists the kinds); it exits 1 when one
of them is an error.
"""
from __future__ import annotations

import argparse
import difflib
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import FrozenSet, Iterator, List, Optional, Set, Tuple

from . import Agent, AgentArchitecture, AslSyntaxError
from .semantics.unifier import ARITH_FUNCS
from .stdlib import REGISTRY
from .stdlib.refused import REFUSED, refusal
from .syntax.lexer import Token, line_col, tokenize


@dataclass(frozen=True)
class Finding:
    file: str
    line: int
    column: int
    message: str
    severity: str = "warning"

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}: {self.severity}: {self.message}"


def known_internal_actions() -> FrozenSet[str]:
    """Internal actions and the dotted arithmetic functions (`.length(L)` in an expression)."""
    return frozenset(set(REGISTRY) - set(REFUSED)) | {name for name, _ in ARITH_FUNCS if name.startswith(".")}


def unknown_internal_actions(path: Path) -> List[Finding]:
    """Every `.name` in the program (and the files it includes) that is not a known action."""
    known = known_internal_actions()
    out = []
    for file, text, tok in _tokens(path, set()):
        if tok.kind == "ia" and tok.text not in known:
            line, col = line_col(text, tok.pos)
            out.append(Finding(file, line, col, _unknown_message(tok.text, known)))
    return out


def refused_internal_actions(path: Path) -> List[Finding]:
    """Every Jason internal action the program uses that needs a runtime jasonpy has not (errors)."""
    out = []
    for file, text, tok in _tokens(path, set()):
        if tok.kind == "ia" and tok.text in REFUSED:
            line, col = line_col(text, tok.pos)
            out.append(Finding(file, line, col, refusal(tok.text), "error"))
    return out


def _unknown_message(name: str, known: FrozenSet[str]) -> str:
    close = difflib.get_close_matches(name, sorted(known), n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    return f"unknown internal action '{name}'{hint}: not in jasonpy's standard library"


def _tokens(path: Path, seen: Set[Path]) -> Iterator[Tuple[str, str, Token]]:
    """(file, text, token) over path and, where `{ include("f") }` stands, over f (once each)."""
    if path.resolve() in seen:
        return
    seen.add(path.resolve())
    text = path.read_text()
    toks = tokenize(text, str(path))
    for k, tok in enumerate(toks):
        yield str(path), text, tok
        included = _included_file(toks, k)
        if included is not None:
            yield from _tokens(path.parent / included, seen)


def _included_file(toks: List[Token], k: int) -> Optional[str]:
    """The file name when toks[k:] starts with `{ include ( "f" )`, as the parser reads it."""
    shape = [("op", "{"), ("atom", "include"), ("op", "("), ("str", None)]
    window = toks[k:k + len(shape)]
    if len(window) < len(shape):
        return None
    for tok, (kind, text) in zip(window, shape):
        if tok.kind != kind or (text is not None and tok.text != text):
            return None
    return window[-1].text


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="check_asl", description=__doc__.split("\n")[0])
    ap.add_argument("program")
    ap.add_argument("--lint", action="store_true",
                    help="also check goals, actions, percepts, beliefs, failure plans, unreachable plans "
                         "and singleton variables (exit 1 on an error)")
    ap.add_argument("--manifest", action="append", default=[], metavar="FILE",
                    help="with --lint: a manifest of actions, percepts and messages (jasonpy.manifest; repeatable)")
    a = ap.parse_args(argv)
    try:
        agent = Agent.from_file(a.program, arch=AgentArchitecture())
    except AslSyntaxError as err:
        print(f"agent program error: {err}", file=sys.stderr)
        return 1
    except OSError as err:
        print(f"agent program error: {a.program}: cannot read: {err.strerror or err}", file=sys.stderr)
        return 1
    refused = refused_internal_actions(Path(a.program))
    for f in refused:
        print(f, file=sys.stderr)
    if refused:
        return 1
    for w in unknown_internal_actions(Path(a.program)):
        print(w, file=sys.stderr)
    errors = _lint(a.program, a.manifest) if a.lint else 0
    if errors:
        return 1
    print(f"{a.program}: {len(list(agent.pl))} plans")
    return 0


def _lint(program: str, manifests: List[str]) -> int:
    """Print the lint findings on stderr; the number of errors among them (-1: a bad manifest)."""
    from . import lint, manifest
    try:
        m = manifest.load(manifests)
    except manifest.ManifestError as err:
        print(f"manifest error: {err}", file=sys.stderr)
        return -1
    missing = [s for s in ("actions", "percepts") if not m.has(s)]
    if missing:
        print(f"{program}: lint: no {' or '.join(missing)} in the manifests: "
              f"{'actions' if 'actions' in missing else ''}"
              f"{' and ' if len(missing) == 2 else ''}"
              f"{'percepts and never-added beliefs' if 'percepts' in missing else ''} not checked",
              file=sys.stderr)
    findings = lint.lint(program, m)
    for f in findings:
        print(f, file=sys.stderr)
    return sum(f.is_error for f in findings)


if __name__ == "__main__":
    sys.exit(main())
