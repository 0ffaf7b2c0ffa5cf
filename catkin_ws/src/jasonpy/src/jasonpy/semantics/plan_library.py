"""Plan library: plans in source order, indexed by trigger type and predicate indicator."""
from __future__ import annotations

from typing import Dict, List, Optional

from ..syntax.plans import AUTO_LABEL, Plan, Trigger
from ..syntax.terms import SOURCE_SELF, Struct, Term


def label_key(label: Term) -> str:
    """What names a plan in the library (Jason's getStringForLabel): the label's namespace, functor
    and arguments, not its annotations; `m::l` (a module's `@l`) and `l` are two plans."""
    if type(label) is not Struct:
        return str(label)
    key = label.functor if label.ns is None else f"{label.ns}::{label.functor}"
    return key + "".join(str(a) for a in label.args) if label.args else key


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
        self.by_label: Dict[str, Plan] = {}   # label_key -> plan
        self._auto = 0
        # Jason's hasUserKqmlReceivedPlans: a program's own kqml_received plan turns off the
        # shortcut that adds told beliefs and achieve goals without going through the KQML plans
        self.user_kqml = False
        self.version = 0  # counts additions and removals (priorities.py re-reads on a change)

    def add(self, plan: Plan, end: bool = True, src: Optional[Struct] = None) -> Plan:
        """src: the `source(S)` of a plan given at run time (.add_plan); None for a program's (self)."""
        if plan.label is None or plan.label.functor == AUTO_LABEL:
            self._auto += 1
            while f"p__{self._auto}" in self.by_label:  # Jason's getUniqueLabel skips a label written
                self._auto += 1
            plan.label = Struct(f"p__{self._auto}", (), plan.label.annots if plan.label is not None else ())
        elif label_key(plan.label) in self.by_label:
            # Jason's message: with the source when the plan was given at run time (.add_plan)
            shown = plan.label if src is None or plan.label.has_source() else plan.label.add_annots((src,))
            raise ValueError(f"There already is a plan with label {shown}")
        if not plan.label.has_source():
            # Jason's labels carry who gave the plan: printed in plan terms, used by .remove_plan
            plan.label = plan.label.add_annots((src or SOURCE_SELF,))
        self.by_label[label_key(plan.label)] = plan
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

    def remove(self, key: str) -> Optional[Plan]:
        """The plan whose label_key is key, taken out of the library."""
        plan = self.by_label.pop(key, None)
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
