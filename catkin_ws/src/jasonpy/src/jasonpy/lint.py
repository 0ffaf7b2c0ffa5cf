"""`check_asl --lint`: what a program gets wrong beyond its syntax, found before it runs.

Each finding is `file:line:col: kind: message`. The kinds, errors first (an error makes check_asl
exit 1, so a launch file's check stops roslaunch):

* `no-plan` (error): a goal posted (`!g`, `!!g`, an initial `!g.`, `?g` that no belief answers, an
  achieve message of the manifest) with no relevant plan: Jason drops it with a warning at run time;
* `unknown-action` (error): an action the body does not accept (the manifest's `actions`), by
  name/arity or by an argument value;
* `unknown-percept` (error): a percept read (in a context, a test goal, a plan's trigger) with an
  arity or a value that no node produces (the manifest's `percepts`);
* `never-added` (error): a belief read that nothing adds: not the program (`+b`, an initial belief,
  a rule), not a percept, not a message (manifest `tell`); the test can never hold;
* `no-failure-plan` (warning): a goal that can fail (no plan for it applies whatever the beliefs)
  with no `-!g` plan, nor one for a goal that posts it: Jason drops the whole intention;
* `unreachable-plan` (warning): a plan never chosen, because one chosen before it (file order, or
  priority) has the same trigger, no context and a trigger at least as general;
* `singleton` (warning): a named variable used once in a plan (write `_` or `_Name`).

Action, percept and never-added checks need the manifests (`jasonpy.manifest`); without them they
are skipped and check_asl says so. A finding that is intended is suppressed by a comment on its
line or the line above: `// lint: ignore singleton (why)` (several kinds: `ignore a, b`).
"""
from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Iterable, Iterator, List, Optional, Set, Tuple

from .manifest import Entry, Manifest
from .semantics.priorities import label_priority
from .semantics.unifier import rename_vars, unify, var_occurrences
from .syntax.lexer import Token, line_col, tokenize
from .syntax.parser import parse_program
from .syntax.plans import (ACHIEVE, ACHIEVE_NF, ACTION, ADD_BEL, ADD_BEL_BEGIN, ADD_BEL_END, ADD_BEL_NF,
                           CONSTRAINT, DEL_ADD_BEL, FOR, IF, TEST, WHILE, BodyStep, Plan, Program, Rule)
from .syntax.terms import Cons, Num, OpNode, Log, Struct, Term, Var

ERRORS = ("no-plan", "unknown-action", "unknown-percept", "never-added")
WARNINGS = ("no-failure-plan", "unreachable-plan", "singleton")
KINDS = ERRORS + WARNINGS
ADDS = (ADD_BEL, ADD_BEL_BEGIN, ADD_BEL_END, ADD_BEL_NF, DEL_ADD_BEL)
_IGNORE = re.compile(r"//\s*lint:\s*ignore\s+([a-z\-]+(?:\s*,\s*[a-z\-]+)*)")

Key = Tuple[str, int]


@dataclass(frozen=True)
class LintFinding:
    file: str
    line: int
    column: int
    kind: str
    message: str

    @property
    def is_error(self) -> bool:
        return self.kind in ERRORS

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}: {self.kind}: {self.message}"


# -- walking a program --------------------------------------------------------------------------

def steps(body: Iterable[BodyStep]) -> Iterator[BodyStep]:
    """Every step of a body, those inside if/while/for blocks included."""
    for s in body:
        yield s
        if s.kind == IF:
            then, els = s.extra
            yield from steps(then)
            if els is not None:
                yield from steps(els)
        elif s.kind in (WHILE, FOR):
            yield from steps(s.extra[0])


def literals_read(f: Optional[Term]) -> Iterator[Struct]:
    """The belief literals a logical formula tests (internal actions and `true` excluded)."""
    if f is None:
        return
    t = type(f)
    if t is Log:
        yield from literals_read(f.a)
        yield from literals_read(f.b)
    elif t is Struct and not f.functor.startswith(".") and f.functor not in ("true", "false"):
        yield f


def _name(lit: Struct) -> str:
    """The functor as the program means it: with its namespace (`m::g`, a module's `g` included),
    so that m::g and g are told apart and named apart; a manifest's names are the default one's."""
    return lit.functor if lit.ns is None else f"{lit.ns}::{lit.functor}"


def _key(lit: Struct) -> Key:
    return _name(lit), len(lit.args)


def _indicator(lit: Struct) -> str:
    return f"{_name(lit)}/{len(lit.args)}"


def _ground(t: Term) -> Term:
    """`t` with each variable replaced by an atom of its own (for "is q an instance of p")."""
    tt = type(t)
    if tt is Var:
        return Struct("v__" + t.name.lower())
    if tt is Struct:
        return Struct(t.functor, tuple(_ground(a) for a in t.args), tuple(_ground(a) for a in t.annots), t.neg,
                      t.ns if t.ns is None else _ground(t.ns))
    if tt is Cons:
        return Cons(_ground(t.head), _ground(t.tail))
    if isinstance(t, OpNode):
        return type(t)(t.op, _ground(t.a), _ground(t.b) if t.b is not None else None)
    return t


def _always_applies(p: Plan) -> bool:
    c = p.context
    return c is None or (type(c) is Struct and c.functor == "true" and not c.args)


def _arg_text(t: Term) -> Optional[str]:
    """A ground atom or number as printed, else None (variables, structures: not checked)."""
    if type(t) is Struct and not t.args and not t.annots:
        return t.functor
    if type(t) is Num:
        return str(t)
    return None


# -- positions ----------------------------------------------------------------------------------

class Locator:
    """file:line:col of a name within a plan, from the program's tokens (the parser keeps lines only)."""

    def __init__(self, path: Path, text: str) -> None:
        self.file = str(path)
        self.tokens: List[Tuple[int, int, Token]] = []
        for tok in tokenize(text, str(path)):
            if tok.kind in ("atom", "var", "ia"):
                line, col = line_col(text, tok.pos)
                self.tokens.append((line, col, tok))
        self.suppressed: Dict[int, Set[str]] = {}
        for n, line in enumerate(text.splitlines(), 1):
            m = _IGNORE.search(line)
            if m:
                kinds = {k.strip() for k in m.group(1).split(",")}
                self.suppressed.setdefault(n, set()).update(kinds)
                self.suppressed.setdefault(n + 1, set()).update(kinds)

    def find(self, name: str, start: int, end: int, nth: int = 0) -> Tuple[int, int]:
        """Line, column of the nth token `name` on lines [start, end); (start, 1) when absent."""
        k = 0
        for line, col, tok in self.tokens:
            if start <= line < end and tok.text == name:
                if k == nth:
                    return line, col
                k += 1
        return start, 1

    def is_suppressed(self, kind: str, line: int) -> bool:
        return kind in self.suppressed.get(line, ())


# -- the checks ---------------------------------------------------------------------------------

class Linter:
    def __init__(self, path: Path, manifest: Optional[Manifest] = None, text: Optional[str] = None) -> None:
        self.path = Path(path)
        text = self.path.read_text() if text is None else text
        self.program: Program = parse_program(text, str(self.path))
        self.manifest = manifest if manifest is not None else Manifest()
        self.loc = Locator(self.path, text)
        self._locs: Dict[str, Locator] = {self.loc.file: self.loc}   # and each {include}d file's
        self.plans = list(self.program.plans)
        self._ends: Dict[Tuple[str, int], int] = {}
        for file in {p.file for p in self.plans}:
            lines = sorted({p.line for p in self.plans if p.file == file})
            self._ends.update({(file, ln): (lines[k + 1] if k + 1 < len(lines) else 10 ** 9)
                               for k, ln in enumerate(lines)})
        self.findings: List[LintFinding] = []
        self.added = self._added()

    # which beliefs something adds
    def _added(self) -> Set[Key]:
        out: Set[Key] = set()
        for b in self.program.beliefs:
            lit = b.head if isinstance(b, Rule) else b
            if type(lit) is Struct:
                out.add(_key(lit))
        for p in self.plans:
            for s in steps(p.body):
                if s.kind in ADDS and type(s.term) is Struct:
                    out.add(_key(s.term))
        return out

    def _adds_any(self) -> bool:
        """A `+X` with X a variable can add any belief: never-added cannot be decided."""
        return any(s.kind in ADDS and type(s.term) is Var for p in self.plans for s in steps(p.body))

    def _sources(self) -> Dict[Key, Entry]:
        out = dict(self.manifest.sections["tell"])
        out.update(self.manifest.sections["percepts"])
        return out

    def report(self, kind: str, line: int, col: int, message: str, file: Optional[str] = None) -> None:
        """A finding in the program (file None), an included file (suppressions there count) or a manifest."""
        loc = self._locs.get(file or self.loc.file)
        if loc is not None and loc.is_suppressed(kind, line):
            return
        self.findings.append(LintFinding(file or self.loc.file, line, col, kind, message))

    def _loc_of(self, plan: Plan) -> Locator:
        file = plan.file or self.loc.file
        if file not in self._locs:
            self._locs[file] = Locator(Path(file), Path(file).read_text())
        return self._locs[file]

    def at(self, plan: Plan, name: str, from_line: Optional[int] = None, nth: int = 0) -> Tuple[int, int, str]:
        """line, column and file of the name in the plan."""
        loc = self._loc_of(plan)
        end = self._ends.get((plan.file, plan.line), plan.line + 1)
        return (*loc.find(name, from_line or plan.line, end, nth), loc.file)

    def run(self) -> List[LintFinding]:
        self.check_goals()
        self.check_actions()
        self.check_beliefs_read()
        self.check_failure_plans()
        self.check_unreachable()
        self.check_singletons()
        self.findings.sort(key=lambda f: (f.file != self.loc.file, f.file, f.line, f.column, f.kind))
        return self.findings

    # no-plan ----------------------------------------------------------------------------------
    def _relevant(self, kind: str, lit: Struct) -> bool:
        goal = rename_vars(lit, {})
        return any(p.trigger.op == "+" and p.trigger.kind == kind and type(p.trigger.lit) is Struct
                   and unify(rename_vars(p.trigger.lit, {}), goal, {}) for p in self.plans)

    def _answered(self, lit: Struct) -> bool:
        return _key(lit) in self.added or _key(lit) in self._sources() or not self.manifest.has("percepts")

    def check_goals(self) -> None:
        for g in self.program.goals:
            if type(g) is Struct and not self._relevant("!", g):
                line, col = self.loc.find(g.functor, 1, 10 ** 9)
                self.report("no-plan", line, col, f"initial goal !{g} has no relevant plan (+!{_indicator(g)})")
        for p in self.plans:
            for s in steps(p.body):
                lit = s.term
                if type(lit) is not Struct:
                    continue
                if s.kind in (ACHIEVE, ACHIEVE_NF) and not self._relevant("!", lit):
                    line, col, file = self.at(p, lit.functor, s.line)
                    self.report("no-plan", line, col, f"goal !{lit} has no relevant plan "
                                f"(no +!{_indicator(lit)}){self._hint('!', lit)}", file=file)
                elif s.kind == TEST and not self._relevant("?", lit) and not self._answered(lit):
                    line, col, file = self.at(p, lit.functor, s.line)
                    self.report("no-plan", line, col, f"test goal ?{lit} has no relevant plan and no belief "
                                                      f"answers it", file=file)
        for e in self.manifest.entries("achieve"):
            goal = Struct(e.name, tuple(Var(f"A{k}") for k in range(len(e.args))))
            if not self._relevant("!", goal):
                self.report("no-plan", e.line, 1, f"achieve message {e.indicator} (sent by {e.by}) has no "
                                                  f"relevant plan in {self.loc.file}", file=e.file)

    def _hint(self, kind: str, lit: Struct) -> str:
        """The nearest goal that has plans: the same name in another namespace first, else the
        closest functor (compared without namespaces, which would make every m::x look alike)."""
        names: Dict[str, Set[str]] = {}
        for p in self.plans:
            if p.trigger.kind == kind and type(p.trigger.lit) is Struct:
                names.setdefault(p.trigger.lit.functor, set()).add(_name(p.trigger.lit))
        elsewhere = sorted(names.get(lit.functor, set()) - {_name(lit)})
        if elsewhere:
            return f" (did you mean '{elsewhere[0]}'?)"
        close = difflib.get_close_matches(lit.functor, sorted(names), n=1)
        return f" (did you mean '{sorted(names[close[0]])[0]}'?)" if close else ""

    # unknown-action -----------------------------------------------------------------------------
    def check_actions(self) -> None:
        if not self.manifest.has("actions"):
            return
        known = self.manifest.names("actions")
        for p in self.plans:
            for s in steps(p.body):
                if s.kind != ACTION or type(s.term) is not Struct or (s.term.functor == "true" and not s.term.args):
                    continue      # `<- true` is Jason's empty body
                lit = s.term
                line, col, file = self.at(p, lit.functor, s.line)
                # an action in a namespace (a module's) reaches the body with it: `m::drive(...)`
                entry = self.manifest.get("actions", _name(lit), len(lit.args))
                if entry is None:
                    accepted = ", ".join(sorted(e.indicator for es in known.values() for e in es))
                    if _name(lit) in known:
                        why = f"{lit.functor} takes {' or '.join(e.indicator for e in known[lit.functor])}"
                    else:
                        close = difflib.get_close_matches(_name(lit), sorted(known), n=1)
                        why = f"did you mean '{close[0]}'?" if close else f"accepted: {accepted}"
                    self.report("unknown-action", line, col, f"action {lit} is not in the action manifest ({why})", file=file)
                    continue
                self._check_values("unknown-action", p, s.line, lit, entry, "the body does not accept it")

    def _check_values(self, kind: str, plan: Plan, from_line: int, lit: Struct, entry: Entry, what: str) -> None:
        for k, arg in enumerate(lit.args):
            text = _arg_text(arg)
            if text is None:
                continue
            why = entry.refusal(k, text)
            if why is not None:
                line, col, file = self.at(plan, text, from_line)
                self.report(kind, line, col, f"{lit}: {what}: {why} ({entry.by})", file=file)

    # unknown-percept, never-added -----------------------------------------------------------------
    def _reads(self) -> Iterator[Tuple[Plan, int, Struct]]:
        """(plan, line to search from, literal) for every belief a plan tests or reacts to."""
        for p in self.plans:
            t = p.trigger
            if t.kind == "" and type(t.lit) is Struct:
                yield p, p.line, t.lit
            for lit in literals_read(p.context):
                yield p, p.line, lit
            for s in steps(p.body):
                if s.kind in (TEST, CONSTRAINT, IF, WHILE, FOR):
                    for lit in literals_read(s.term):
                        yield p, s.line, lit

    def check_beliefs_read(self) -> None:
        if not self.manifest.has("percepts"):
            return
        sources = self._sources()
        percepts = self.manifest.names("percepts")
        rule_heads = {_key(b.head) for b in self.program.beliefs if isinstance(b, Rule)}
        decidable = not self._adds_any()
        for p, from_line, lit in self._reads():
            key = _key(lit)
            line, col, file = self.at(p, lit.functor, from_line)
            if key in self.added or key in rule_heads:
                continue
            entry = sources.get(key)
            if entry is not None:
                self._check_values("unknown-percept", p, from_line, lit, entry, "no node perceives it")
            elif _name(lit) in percepts:
                arities = " or ".join(e.indicator for e in percepts[lit.functor])
                self.report("unknown-percept", line, col, f"{lit}: no node perceives {_indicator(lit)} "
                                                          f"(the percept is {arities})", file=file)
            elif decidable:
                close = difflib.get_close_matches(_name(lit), sorted({k[0] for k in self.added | set(sources)}), n=1)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                self.report("never-added", line, col,
                            f"belief {_indicator(lit)} is read but never added: not by this "
                            f"program, not a percept, not a message{hint}", file=file)

    # no-failure-plan ----------------------------------------------------------------------------
    def check_failure_plans(self) -> None:
        goals: Dict[Key, Plan] = {}
        for p in self.plans:
            if p.trigger.op == "+" and p.trigger.kind == "!" and type(p.trigger.lit) is Struct:
                goals.setdefault(_key(p.trigger.lit), p)
        handled = {_key(p.trigger.lit) for p in self.plans
                   if p.trigger.op == "-" and p.trigger.kind == "!" and type(p.trigger.lit) is Struct}
        posters: Dict[Key, Set[Optional[Key]]] = {k: set() for k in goals}
        for g in self.program.goals:
            if type(g) is Struct and _key(g) in posters:
                posters[_key(g)].add(None)             # None: a root (a new intention)
        for e in self.manifest.entries("achieve"):
            if (e.name, len(e.args)) in posters:
                posters[(e.name, len(e.args))].add(None)
        for p in self.plans:
            caller = _key(p.trigger.lit) if p.trigger.kind == "!" and p.trigger.op == "+" else None
            for s in steps(p.body):
                if s.kind in (ACHIEVE, ACHIEVE_NF) and type(s.term) is Struct and _key(s.term) in posters:
                    posters[_key(s.term)].add(caller if s.kind == ACHIEVE else None)
        # a failure climbs the intention's stack to the first goal with a -!g plan (Jason's
        # findEventForFailure): a goal is covered when every goal that posts it is
        covered = set(handled)
        changed = True
        while changed:
            changed = False
            for k, ps in posters.items():
                if k not in covered and ps and None not in ps and ps <= covered:
                    covered.add(k)
                    changed = True
        for k, first in goals.items():
            plans = [p for p in self.plans if p.trigger.op == "+" and p.trigger.kind == "!"
                     and type(p.trigger.lit) is Struct and _key(p.trigger.lit) == k]
            if any(_always_applies(p) and all(type(a) is Var for a in p.trigger.lit.args) for p in plans):
                continue
            if k in covered:
                continue
            line, col, file = self.at(first, first.trigger.lit.functor)
            self.report("no-failure-plan", line, col,
                        f"goal !{k[0]}/{k[1]} can fail (every plan for it has a context or a specific "
                        f"trigger) and no -!{k[0]}/{k[1]} plan handles it, nor one for a goal that posts it: "
                        f"Jason drops the intention", file=file)

    # unreachable-plan ---------------------------------------------------------------------------
    def _selection_order(self, plans: List[Plan]) -> List[Plan]:
        if any(label_priority(p) is not None for p in self.plans):
            return sorted(plans, key=lambda p: -(label_priority(p) or 0.0))
        return plans

    def check_unreachable(self) -> None:
        groups: Dict[tuple, List[Plan]] = {}
        for p in self.plans:
            t = p.trigger
            if type(t.lit) is Struct:
                groups.setdefault((t.op, t.kind) + _key(t.lit), []).append(p)
        for plans in groups.values():
            ordered = self._selection_order(plans)
            for j, q in enumerate(ordered):
                target = _ground(q.trigger.lit)
                for p in ordered[:j]:
                    if _always_applies(p) and unify(rename_vars(p.trigger.lit, {}), target, {}):
                        line, col, file = self.at(q, q.trigger.lit.functor)
                        self.report("unreachable-plan", line, col,
                                    f"this plan for {q.trigger} is never chosen: the plan at line {p.line} "
                                    f"({p.trigger}) has no context and is chosen first", file=file)
                        break

    # singleton ----------------------------------------------------------------------------------
    def check_singletons(self) -> None:
        for p in self.plans:
            names: List[str] = []
            names += var_occurrences(p.trigger.lit)
            if p.context is not None:
                names += var_occurrences(p.context)
            for s in steps(p.body):
                if s.term is not None:
                    names += var_occurrences(s.term)
            for name in sorted(set(names), key=names.index):
                if names.count(name) == 1 and not name.startswith("_"):
                    line, col, file = self.at(p, name)
                    self.report("singleton", line, col, f"variable {name} is used only once in this plan "
                                                        f"(write _ or _{name} if that is meant)", file=file)


def lint(path, manifest: Optional[Manifest] = None) -> List[LintFinding]:
    return Linter(Path(path), manifest).run()
