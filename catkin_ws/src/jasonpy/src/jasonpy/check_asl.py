"""`rosrun jasonpy check_asl PROGRAM.asl`: load an agent program as the reasoner will; exit 1 if it cannot.

Used by the launch files (`<param command=...>`) so a missing program or a syntax error stops roslaunch
with `file:line:column: message` before any node starts; on success it prints a one-line summary.
"""
import sys
from typing import List, Optional

from . import Agent, AgentArchitecture, AslSyntaxError


def main(argv: Optional[List[str]] = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: check_asl PROGRAM.asl", file=sys.stderr)
        return 2
    try:
        agent = Agent.from_file(args[0], arch=AgentArchitecture())
    except AslSyntaxError as err:
        print(f"agent program error: {err}", file=sys.stderr)
        return 1
    except OSError as err:
        print(f"agent program error: {args[0]}: cannot read: {err.strerror or err}", file=sys.stderr)
        return 1
    print(f"{args[0]}: {len(list(agent.pl))} plans")
    return 0


if __name__ == "__main__":
    sys.exit(main())
