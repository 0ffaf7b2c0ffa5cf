"""The paper's debug tool (section 6.1): run an AgentSpeak program against a percepts file, print actions and messages."""
from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path
from typing import List, Optional

from . import Agent, AslSyntaxError, ScriptedArchitecture


def run(program: Path, percepts: Path, inbox: Optional[Path] = None, agent_name: str = "0",
        verbose: bool = False, tro: bool = True, accept_plans: bool = False) -> List[str]:
    """Trace lines (`cycle N action T` / `cycle N outbox M`) of one run, one cycle per percept line.

    accept_plans: take tellHow/untellHow/askHow from other agents, as Jason does by default; off
    unless asked for, as in the reasoner node (`~accept_plans`), so that what is debugged here
    behaves as on the robot.
    """
    lines = percepts.read_text().split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    box = ScriptedArchitecture.read_inbox(inbox.read_text()) if inbox else {}
    arch = ScriptedArchitecture(lines, box, agent_name)
    agent = Agent.from_file(program, name=agent_name, arch=arch, verbose=verbose, tro=tro,
                            accept_plans=accept_plans)
    if verbose:
        agent.listeners.append(lambda s: print(s, file=sys.stderr))
    for _ in range(len(lines)):
        agent.reasoning_cycle()
    return arch.trace


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="asl_debug", description=__doc__)
    ap.add_argument("program")
    ap.add_argument("percepts")
    ap.add_argument("--inbox")
    ap.add_argument("--agent-name", default="0")
    ap.add_argument("--verbose", action="store_true")
    ap.add_argument("--no-tro", action="store_true", help="turn tail-recursion optimisation off")
    ap.add_argument("--accept-plans", action="store_true",
                    help="accept plans from other agents (tellHow, untellHow, askHow), as Jason's "
                         "default is; refused otherwise, as the reasoner node does")
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if a.verbose else logging.WARNING,
                        format="%(levelname)s %(message)s", stream=sys.stderr)
    try:
        trace = run(Path(a.program), Path(a.percepts), Path(a.inbox) if a.inbox else None,
                    a.agent_name, a.verbose, not a.no_tro, a.accept_plans)
    except AslSyntaxError as e:
        print(e, file=sys.stderr)
        return 1
    except OSError as e:
        print(f"asl_debug: {e}", file=sys.stderr)
        return 2
    sys.stdout.write("".join(line + "\n" for line in trace))
    return 0


if __name__ == "__main__":
    sys.exit(main())
