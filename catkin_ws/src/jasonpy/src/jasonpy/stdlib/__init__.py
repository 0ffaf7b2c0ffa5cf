"""Jason's standard internal actions (`.print`, `.findall`, `.send`, ...), registered by name.

Each internal action is one small function `ia(agent, args, u)`: args are the capplied argument
terms, u a private copy of the intention's unifier. It returns True/False, or an iterator of
unifiers (each a solution), and raises IAError for an error (the intention fails the Jason way).
"""
from __future__ import annotations

from typing import Callable, Dict

REGISTRY: Dict[str, Callable] = {}


def internal_action(name: str):
    def deco(fn):
        REGISTRY[name] = fn
        return fn
    return deco


from . import arith, core, lists, intentions, comm, plans  # noqa: E402,F401  (registration)
from . import strings, generators, functions, beliefs, meta, events, refused, containers, fork, control, introspection, files, namespaces  # noqa

from .arity import ARITY, checked  # noqa: E402

for _name in ARITY:
    if _name in REGISTRY:
        REGISTRY[_name] = checked(_name, REGISTRY[_name])
