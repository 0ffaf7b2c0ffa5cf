"""How many arguments each internal action takes (Jason 3.3.2's getMinArgs/getMaxArgs, inherited
where Jason's class inherits them); a call with another count fails with Jason's reason."""
from __future__ import annotations

from typing import Callable, Dict, Optional, Tuple

from ..semantics.reasoning_cycle import IAError

N = None  # no upper bound

ARITY: Dict[str, Tuple[int, Optional[int]]] = {
    ".abolish": (1, 1), ".add_annot": (3, 3), ".add_nested_source": (3, 3), ".add_plan": (1, 3),
    ".asserta": (1, 1), ".assertz": (1, 1), ".at": (2, 2), ".atom": (1, 1), ".belief": (1, 1),
    ".broadcast": (2, 2), ".copy_term": (2, 2), ".count": (2, 2), ".current_intention": (1, 1),
    ".date": (3, 3), ".delete": (3, 4), ".desire": (1, 2), ".difference": (3, 3), ".done": (0, 1),
    ".drop_all_desires": (0, 0), ".drop_all_events": (0, 0), ".drop_all_intentions": (0, 0),
    ".drop_desire": (0, 1), ".drop_event": (0, 1), ".drop_future_intention": (1, 1),
    ".drop_intention": (0, 1), ".empty": (1, 1), ".eval": (2, 2), ".fail_goal": (1, 1),
    ".findall": (3, 3), ".foreach": (2, 2), ".fork": (2, N), ".ground": (1, 1),
    ".if_then_else": (2, 3), ".include": (1, 2), ".intend": (1, 2), ".intention": (2, 4),
    ".internal_action": (1, 1), ".intersection": (3, 3), ".length": (2, 2), ".list": (1, 1),
    ".list_files": (2, 3), ".literal": (1, 1), ".loop": (2, 2), ".lower_case": (2, 2),
    ".max": (2, 3), ".member": (2, 2), ".min": (2, 3), ".my_name": (1, 1), ".namespace": (1, 1), ".namespace_get_prop": (2, 4),
    ".namespace_set_prop": (3, 3), ".nano_time": (1, 1),
    ".nth": (3, 3), ".number": (1, 1), ".perceive": (0, 0), ".plan_label": (2, 2),
    ".prefix": (2, 2), ".puts": (1, 2), ".random": (1, 3), ".range": (3, 4),
    ".relevant_plan": (2, 2), ".relevant_plans": (2, 3), ".relevant_rules": (2, 2),
    ".remove_plan": (1, 2), ".rename_apart": (2, 2), ".replace": (4, 4), ".resume": (1, 1),
    ".reverse": (2, 2), ".send": (3, 5), ".setof": (3, 3), ".shuffle": (2, 2), ".signal": (1, 2),
    ".sort": (2, 2), ".string": (1, 1), ".structure": (1, 1), ".sublist": (2, 2),
    ".substring": (2, 4), ".succeed_goal": (1, 1), ".suffix": (2, 2), ".suspend": (0, 1),
    ".suspended": (2, 2), ".term2string": (2, 2), ".time": (3, 4), ".type": (2, 2),
    ".union": (3, 3), ".upper_case": (2, 2), ".version": (1, 1), ".wait": (1, 3),
}


def checked(name: str, fn: Callable) -> Callable:
    lo, hi = ARITY[name]
    # Jason's JasonException.createWrongArgumentNb text
    if lo == hi:
        expected = " One argument is expected." if lo == 1 else f" {lo} arguments are expected."
    else:
        expected = f" From {lo} to {hi if hi is not None else 2147483647} arguments are expected."
    msg = (f"The internal action '{name.rsplit('.', 1)[-1]}' has not received the required number "
           f"of argument(s).{expected}")

    def ia(ag, args, u):
        n = len(args)
        if n < lo or (hi is not None and n > hi):
            raise IAError(msg, "wrong_arguments")
        return fn(ag, args, u)
    ia.__wrapped__ = fn
    return ia
