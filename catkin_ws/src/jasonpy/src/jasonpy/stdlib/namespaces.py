"""Namespaces (`ns::b`): .namespace, .namespace_get_prop and .namespace_set_prop, over the belief
base's namespaces and their properties, in the order Jason's hash maps iterate them."""
from __future__ import annotations

from ..semantics.java_order import hashmap_order, namespace_order
from ..semantics.reasoning_cycle import IAError
from ..semantics.unifier import each_unifier, unify
from ..syntax.parser import LOCAL_PREFIX
from ..syntax.terms import Struct, Term, Var, ns_term
from . import internal_action


def _ns_atom(t: Term, what: str) -> Struct:
    if type(t) is not Struct or t.args or t.annots or t.neg:
        raise IAError(f"{what}: first argument must be an atom or variable.", "wrong_arguments")
    return t


def _key(ns: Struct):
    """The belief base's key of a namespace atom (None for the default one)."""
    return None if ns.functor == "default" else Struct(ns.functor)


@internal_action(".namespace")
def namespace(ag, args, u):
    """Whether the argument is a namespace of the belief base; a variable enumerates them (never a
    local one: no variable takes it)."""
    t = args[0]
    if type(t) is not Var:
        return _key(_ns_atom(t, ".namespace")) in ag.bb.namespaces
    return each_unifier(t, [ns_term(ns) for ns in namespace_order(ag.bb.namespaces)
                     if ns is None or ns.functor[0] != LOCAL_PREFIX], u)


@internal_action(".namespace_set_prop")
def namespace_set_prop(ag, args, u):
    ns = _ns_atom(args[0], ".namespace_set_prop")
    key = _ns_atom(args[1], ".namespace_set_prop")
    ag.bb.ns_props.setdefault(_key(ns), {})[key] = args[2]
    return True


@internal_action(".namespace_get_prop")
def namespace_get_prop(ag, args, u):
    props = ag.bb.ns_props.get(_key(_ns_atom(args[0], ".namespace_get_prop")), {})
    if type(args[1]) is not Var:
        v = props.get(args[1])
        if v is not None:
            return unify(v, args[2], u)
        # Jason answers true, binding nothing, for a key that is not there and no default
        return unify(args[3], args[2], u) if len(args) == 4 else True
    return _props(u, args, props)


def _props(u, args, props):
    # Jason keeps them in a java.util.HashMap (dicts keep insertion order, as it wants)
    for key in hashmap_order(props):
        u2 = dict(u)
        if unify(args[1], key, u2):
            if len(args) == 3:
                unify(args[2], props[key], u2)  # Jason keeps the solution whether the value unifies or not
            yield u2
