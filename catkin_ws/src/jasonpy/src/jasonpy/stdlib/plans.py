"""Plan-library internal actions: .add_plan, .remove_plan, .relevant_plans, .plan_label."""
from __future__ import annotations

from ..semantics.plan_library import label_key
from ..semantics.reasoning_cycle import IAError
from ..semantics.unifier import unify
from ..syntax.lexer import AslSyntaxError
from ..syntax.parser import parse_plan, parse_term
from ..syntax.plans import Plan
from ..syntax.terms import NIL, PlanTerm, Str, Struct, Var, list_items, make_list
from . import internal_action


def _to_plan(t, src) -> Plan:
    if isinstance(t, PlanTerm) and t.plan is not None:
        p = t.plan
    elif type(t) is Str:
        try:
            p = parse_plan(t.val, "plan string")
        except AslSyntaxError as e:
            raise IAError(f".add_plan: {e}")
    else:
        raise IAError(f".add_plan: {t} is not a plan", "wrong_arguments")
    return Plan(p.label, p.trigger, p.context, p.body, str(src), p.line, p.src_line)


@internal_action(".add_plan")
def add_plan(ag, args, u):
    src = args[1] if len(args) > 1 else Struct("self")
    end = not (len(args) > 2 and str(args[2]) == "begin")
    items = list_items(args[0])
    for t in (items if items is not None else [args[0]]):
        try:
            ag.plan_added(ag.pl.add(_to_plan(t, src), end=end, src=Struct("source", (src,))))
        except ValueError as e:  # a label already there: Jason's message as it is
            raise IAError(str(e))
    return True


def _label_of(t) -> str:
    """The label_key a .remove_plan argument names: a label, or a string "@l" as in Jason's book."""
    if type(t) is Str:
        text = t.val[1:] if t.val.startswith("@") else t.val
        try:
            t = parse_term(text)
        except AslSyntaxError:
            return text
    return label_key(t)


@internal_action(".remove_plan")
def remove_plan(ag, args, u):
    """Jason: takes the source off the plan's label; the plan goes when it has no source left."""
    src = Struct("source", (args[1] if len(args) > 1 else Struct("self"),))
    label = args[0].plan.label if isinstance(args[0], PlanTerm) and args[0].plan else args[0]
    items = list_items(label)
    for t in (items if items is not None else [label]):
        name = _label_of(t)
        p = ag.pl.by_label.get(name)
        if p is None or src not in p.label.annots:
            continue
        p.label = p.label.with_annots(tuple(a for a in p.label.annots if a != src))
        if not p.label.has_source():
            ag.pl.remove(name)
    return True


def _relevant(ag, t):
    trig = _trigger_of(t)
    out = []
    for p in ag.pl.candidates(trig):
        if unify(p.trigger.lit, trig.lit, {}) or unify(trig.lit, p.trigger.lit, {}):
            out.append(p)
    return out


def _trigger_of(t):
    """The trigger of `{+!g}`, of a plan term, or of a string `"+!g"` (Jason's tryToGetTrigger)."""
    if type(t) is Str:  # Jason's Trigger.tryToGetTrigger reads a trigger from a string too
        try:
            t = PlanTerm(trigger=parse_plan(t.val + ".", "trigger string").trigger)
        except AslSyntaxError:
            raise IAError(f".relevant_plans: {t} is not a trigger", "wrong_arguments")
    trig = t.trigger if isinstance(t, PlanTerm) and t.trigger is not None else None
    if trig is None and isinstance(t, PlanTerm) and t.plan is not None:
        trig = t.plan.trigger
    if trig is None:
        raise IAError(f"{t} is not a trigger like {{+!g}}", "wrong_arguments")
    return trig


@internal_action(".relevant_plans")
def relevant_plans(ag, args, u):
    plans = _relevant(ag, args[0])
    ok = unify(args[1], make_list([PlanTerm(plan=p) for p in plans]), u)
    if ok and len(args) > 2:
        ok = unify(args[2], make_list([p.label for p in plans]), u)
    return ok


@internal_action(".plan_label")
def plan_label(ag, args, u):
    """The plan of a label, the label of a plan term, or (both unbound) every plan in turn."""
    label = args[1]
    if type(label) is Var and isinstance(args[0], PlanTerm) and args[0].plan is not None:
        return unify(label, args[0].plan.label, u)
    if type(label) is Var:
        return _every_plan(ag, args[0], label, u)
    p = ag.pl.by_label.get(label_key(label) if type(label) is Struct else str(label))
    if p is None:
        return False
    return unify(args[0], PlanTerm(plan=p), u)


_ = NIL


def _every_plan(ag, plan_var, label_var, u):
    for p in list(ag.pl):
        u2 = dict(u)
        if unify(label_var, p.label, u2) and unify(plan_var, PlanTerm(plan=p), u2):
            yield u2
