"""`rosrun mailbot_perception check_map MAP.yaml`: load a map as every node will; file:line errors, exit 1.

Used by the launch files (`<param command=...>`) so a missing or broken map stops roslaunch before
any node starts; on success it prints a one-line summary, which becomes the param's value.
"""
import sys
from typing import List, Optional

from .maps import MapError, load_map


def main(argv: Optional[List[str]] = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: check_map MAP.yaml", file=sys.stderr)
        return 2
    try:
        m = load_map(args[0])
    except MapError as err:
        print(err, file=sys.stderr)   # file:line: what, one line per problem, as compilers do
        return 1
    print(f"{m.name}: {len(m.posts)} posts, {len(m.edges)} edges, docks {','.join(m.docks) or 'none'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
