"""Jason's internal actions that need a runtime jasonpy does not have: a GUI, JADE, a
multi-agent system (other agents to create, kill or list), a directory facilitator. They are refused
by name: check_asl rejects a program using one, and running one fails the plan with that reason."""
from __future__ import annotations

from typing import Dict

from ..semantics.reasoning_cycle import IAError
from . import internal_action

# name -> what it needs that a single jasonpy agent has not
REFUSED: Dict[str, str] = {
    ".all_names": "a multi-agent system (the names of the other agents)",
    ".create_agent": "a multi-agent system (agents created at run time)",
    ".kill_agent": "a multi-agent system (agents killed at run time)",
    ".clone": "a multi-agent system (a copy of this agent run as another agent)",
    ".stopMAS": "a multi-agent system to stop",
    ".df_register": "a directory facilitator (JADE or Jason's MAS runtime)",
    ".df_deregister": "a directory facilitator (JADE or Jason's MAS runtime)",
    ".df_search": "a directory facilitator (JADE or Jason's MAS runtime)",
    ".df_subscribe": "a directory facilitator (JADE or Jason's MAS runtime)",
    ".save_agent": "Jason's agent serialisation (a .asl with its mind written back to disk)",
    ".get_src_info": "the source position of every term, which jasonpy does not keep",
}


def refusal(name: str) -> str:
    return f"internal action '{name}' is not supported by jasonpy: it needs {REFUSED[name]}"


def _refuse(name: str):
    def ia(ag, args, u):
        raise IAError(refusal(name), "unsupported_internal_action")
    return ia


for _name in REFUSED:
    internal_action(_name)(_refuse(_name))
