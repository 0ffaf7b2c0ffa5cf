"""Internal actions that read files: `.include(File)` at run time and `.list_files`."""
from __future__ import annotations

import os
import re
from pathlib import Path

from ..semantics.circumstance import Event
from ..semantics.reasoning_cycle import IAError
from ..semantics.unifier import unify
from ..syntax.lexer import AslSyntaxError
from ..syntax.parser import parse_program
from ..syntax.plans import Rule, Trigger
from ..syntax.terms import SOURCE_SELF, Str, make_list
from . import internal_action


@internal_action(".include")
def include(ag, args, u):
    """Loads a file's beliefs, rules, plans and goals into the running agent (path relative to
    the agent's program, as the include directive's)."""
    if not args or type(args[0]) is not Str:
        raise IAError(".include needs a file name string", "wrong_arguments")
    base = Path(ag.source_file).parent if ag.source_file != "<text>" else Path(".")
    path = base / args[0].val
    try:
        prog = parse_program(path.read_text(), str(path))
    except OSError as e:
        raise IAError(f".include: cannot read {path}: {e.strerror}")
    except AslSyntaxError as e:
        raise IAError(f".include: {e}")
    url = (Str(path.name),)
    for p in prog.plans:
        try:
            ag.plan_added(ag.pl.add(p))
        except ValueError as e:
            raise IAError(f".include: {e}")
        from ..syntax.terms import Struct
        p.label = p.label.add_annots((Struct("url", url),))
    for b in reversed(prog.beliefs):
        if isinstance(b, Rule):
            ag.bb.add_rule(b)
        else:
            ag.add_bel(b if b.has_source() else b.add_annots((SOURCE_SELF,)))
    for g in prog.goals:
        ag.C.add_event(Event(Trigger("+", "!", g if g.has_source() else g.add_annots((SOURCE_SELF,)))))
    return True


@internal_action(".list_files")
def list_files(ag, args, u):
    """`.list_files(Folder, [Regex,] Files)`: every file below Folder whose name matches."""
    if len(args) not in (2, 3) or type(args[0]) is not Str:
        raise IAError(".list_files needs a folder string", "wrong_arguments")
    pattern = args[1].val if len(args) == 3 and type(args[1]) is Str else ".*"
    try:
        rx = re.compile(pattern)
    except re.error as e:
        raise IAError(f".list_files: bad pattern {pattern}: {e}", "wrong_arguments")
    found = []
    for root, dirs, names in os.walk(args[0].val):
        dirs.sort()
        for n in sorted(names):
            if rx.fullmatch(n):
                found.append(Str(os.path.join(root, n)))
    return unify(make_list(found), args[-1], u)
