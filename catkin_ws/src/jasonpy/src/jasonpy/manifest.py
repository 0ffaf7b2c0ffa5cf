"""What an agent's world offers it: the actions its body accepts, the percepts and messages it sends.

`check_asl --lint` reads a program against these (`jasonpy.lint`). Each part of a robot describes
its own side in a manifest kept beside its code (mailbot: the action translator's
`actions.manifest`, the perception nodes' `percepts.manifest`, the user interface's
`messages.manifest`); any number of files merge into one `Manifest`. A manifest is written in
AgentSpeak itself, one fact per entry, read by this package's parser (so it needs nothing else):

    // what the action translator accepts
    action(drive([forward, left, right, stop, spiral]))[by(action_translator)].
    action(setDestination(atom))[by(action_translator)].
    percept(line([center, left, right, across, lost]))[by(sensor_node)].
    achieve(collectAndDeliverMail(atom, atom))[by(user_interface)].     // goals others post
    tell(dockStation(atom))[by(user_interface)].                         // beliefs others add

Each argument of the entry's literal says what that argument may be: a list of the atoms (or
numbers) it takes, or one of `atom`, `number`, `any`. `by(WHO)` (optional) names who offers it.
A malformed file is refused with `file:line:col: what` (ManifestError).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Tuple, Union

from .syntax.lexer import AslSyntaxError
from .syntax.parser import Parser
from .syntax.terms import Num, Struct, Term, list_items

SECTIONS = {"action": "actions", "percept": "percepts", "achieve": "achieve", "tell": "tell"}
KINDS = ("atom", "number", "any")

ArgSpec = Union[str, Tuple[str, ...]]     # a kind, or the values it may take (as Jason prints them)


class ManifestError(Exception):
    """A manifest that cannot be read, as `file:line:col: what`."""


@dataclass(frozen=True)
class Entry:
    name: str
    args: Tuple[ArgSpec, ...]
    by: str            # who offers it (a node), or the file it comes from
    file: str
    line: int

    @property
    def indicator(self) -> str:
        return f"{self.name}/{len(self.args)}"

    def refusal(self, index: int, value: str) -> Optional[str]:
        """Why `value` (a ground argument as printed) is not what argument `index` takes, or None."""
        spec = self.args[index]
        if spec == "any":
            return None
        if spec == "atom":
            return None if _is_atom(value) else f"argument {index + 1} of {self.indicator} must be an atom"
        if spec == "number":
            return None if _is_number(value) else f"argument {index + 1} of {self.indicator} must be a number"
        if value in spec:
            return None
        return f"argument {index + 1} of {self.indicator} is one of {', '.join(spec)}"


@dataclass
class Manifest:
    sections: Dict[str, Dict[Tuple[str, int], Entry]] = field(
        default_factory=lambda: {s: {} for s in SECTIONS.values()})
    declared: Dict[str, List[str]] = field(default_factory=dict)    # file -> the sections it has

    def has(self, section: str) -> bool:
        return any(section in s for s in self.declared.values())

    def get(self, section: str, name: str, arity: int) -> Optional[Entry]:
        return self.sections[section].get((name, arity))

    def entries(self, section: str) -> List[Entry]:
        return list(self.sections[section].values())

    def names(self, section: str) -> Dict[str, List[Entry]]:
        out: Dict[str, List[Entry]] = {}
        for e in self.sections[section].values():
            out.setdefault(e.name, []).append(e)
        return out

    def add_file(self, path: Path) -> None:
        try:
            text = path.read_text()
        except OSError as exc:
            raise ManifestError(f"{path}: cannot read manifest: {exc.strerror or exc}")
        declared = self.declared.setdefault(str(path), [])
        p = Parser(text, str(path))
        try:
            while p.peek().kind != "eof":
                first = p.peek()
                fact = p.literal()
                p.expect(".")
                section, entry = self._entry(path, p, first, fact)
                if (entry.name, len(entry.args)) in self.sections[section]:
                    raise p.err(first, f"{entry.indicator} is given twice in '{section}'")
                self.sections[section][(entry.name, len(entry.args))] = entry
                if section not in declared:
                    declared.append(section)
        except AslSyntaxError as err:
            raise ManifestError(str(err)) from None

    def _entry(self, path: Path, p: Parser, first, fact: Term) -> Tuple[str, Entry]:
        if type(fact) is not Struct or fact.functor not in SECTIONS or len(fact.args) != 1 \
                or type(fact.args[0]) is not Struct:
            raise p.err(first, "an entry is action(...), percept(...), achieve(...) or tell(...) of one literal")
        lit = fact.args[0]
        by = str(path)
        for a in fact.annots:
            if type(a) is Struct and a.functor == "by" and len(a.args) == 1:
                by = str(a.args[0])
            else:
                raise p.err(first, f"unknown annotation '{a}' (only by(WHO))")
        args = tuple(_spec(p, first, lit, k, a) for k, a in enumerate(lit.args))
        return SECTIONS[fact.functor], Entry(lit.functor, args, by, str(path), p.line_of(first))


def _spec(p: Parser, first, lit: Struct, k: int, arg: Term) -> ArgSpec:
    if type(arg) is Struct and not arg.args and arg.functor in KINDS:
        return arg.functor
    items = list_items(arg)
    if items:
        values = []
        for v in items:
            if type(v) is Num or (type(v) is Struct and not v.args and not v.annots):
                values.append(str(v))
            else:
                raise p.err(first, f"{lit.functor}: argument {k + 1}: '{v}' is neither an atom nor a number")
        return tuple(values)
    raise p.err(first, f"{lit.functor}: argument {k + 1} is a list of values or one of {', '.join(KINDS)}, "
                       f"not '{arg}'")


def load(paths: Iterable[Union[str, Path]]) -> Manifest:
    m = Manifest()
    for p in paths:
        m.add_file(Path(p))
    return m


def _is_atom(text: str) -> bool:
    return bool(text) and text[0].islower() and text.isascii() and all(c.isalnum() or c == "_" for c in text)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
