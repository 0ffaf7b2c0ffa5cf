"""Plan library: plans in source order, indexed by trigger type and predicate indicator."""
from __future__ import annotations

from typing import Dict, List, Optional

from ..syntax.plans import Plan, Trigger
from ..syntax.terms import SOURCE_SELF, Struct


def _key(t: Trigger):
    lit = t.lit
    if type(lit) is Struct:
        return (t.op, t.kind, lit.functor, len(lit.args))
    return None


class PlanLibrary:
    def __init__(self) -> None:
        self.plans: List[Plan] = []
        self.index: Dict[tuple, List[Plan]] = {}
        self.var_plans: List[Plan] = []   # plans whose trigger literal is a variable
        self.by_label: Dict[str, Plan] = {}
        self._auto = 0
        # Jason's hasUserKqmlReceivedPlans: a program's own kqml_received plan turns off the
        # shortcut that adds told beliefs and achieve goals without going through the KQML plans
        self.user_kqml = False
        self.version = 0  # counts additions and removals (priorities.py re-reads on a change)

    def add(self, plan: Plan, end: bool = True, src: Struct = SOURCE_SELF) -> Plan:
        if plan.label is None:
            self._auto += 1
            plan.label = Struct(f"p__{self._auto}")
        elif plan.label.functor in self.by_label:
            raise ValueError(f"there already is a plan with label {plan.label.functor}")
        if not plan.label.has_source():
            # Jason's labels carry who gave the plan: printed in plan terms, used by .remove_plan
            plan.label = plan.label.add_annots((src,))
        self.by_label[plan.label.functor] = plan
        self.version += 1
        k = _key(plan.trigger)
        if k is not None and k[2] == "kqml_received" and plan.source != "kqml":
            self.user_kqml = True
        if k is None:
            lst = self.var_plans
        else:
            lst = self.index.setdefault(k, [])
        if end:
            lst.append(plan)
            self.plans.append(plan)
        else:
            lst.insert(0, plan)
            self.plans.insert(0, plan)
        return plan

    def remove(self, label: str) -> Optional[Plan]:
        plan = self.by_label.pop(label, None)
        if plan is None:
            return None
        self.plans.remove(plan)
        self.version += 1
        k = _key(plan.trigger)
        lst = self.var_plans if k is None else self.index[k]
        lst.remove(plan)
        if k is not None and not lst:
            del self.index[k]
        return plan

    def candidates(self, trigger: Trigger) -> List[Plan]:
        lst = self.index.get(_key(trigger), ())
        if self.var_plans:
            vs = [p for p in self.var_plans if p.trigger.op == trigger.op and p.trigger.kind == trigger.kind]
            if vs:
                return sorted(list(lst) + vs, key=self.plans.index)
        return lst

    def has_candidate(self, trigger: Trigger) -> bool:
        return bool(self.index.get(_key(trigger))) or any(
            p.trigger.op == trigger.op and p.trigger.kind == trigger.kind for p in self.var_plans)

    def __iter__(self):
        return iter(list(self.plans))

    def __len__(self) -> int:
        return len(self.plans)
