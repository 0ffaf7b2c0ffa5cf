"""`rosrun mailbot_web adduser NAME --role staff`: add a user of the web app (asks for the password).

    rosrun mailbot_web adduser alice --role staff                  # asks twice for the password
    echo "$PASSWORD" | rosrun mailbot_web adduser olga --role operator --password-stdin
    rosrun mailbot_web adduser alice --token "campus mail system"  # an API token for a user (shown once)
    rosrun mailbot_web adduser --list

No master needed. The file is the server's default (users.db beside the dispatcher's store in
$ROS_HOME/mailbot_service/) unless --db names another.
"""
from __future__ import annotations

import argparse
import getpass
import sys
from typing import List, Optional

from mailbot_web.users import UserError, UserStore, parse_role


def default_db() -> str:
    from mailbot_web.nodes.server import default_users_db
    return default_users_db()


def _password(from_stdin: bool) -> str:
    if from_stdin:
        return sys.stdin.readline().rstrip("\n")
    first = getpass.getpass("password: ")
    if getpass.getpass("again: ") != first:
        raise UserError("the two passwords differ")
    return first


def main(argv: Optional[List[str]] = None) -> None:
    ap = argparse.ArgumentParser(prog="adduser", description=__doc__.split("\n")[0])
    ap.add_argument("name", nargs="?")
    ap.add_argument("--role", default="staff", help="staff (default) or operator")
    ap.add_argument("--db", help="the users file (default: users.db beside the dispatcher's store)")
    ap.add_argument("--password-stdin", action="store_true", help="read the password from one line of stdin")
    ap.add_argument("--set-password", action="store_true", help="change an existing user's password")
    ap.add_argument("--token", metavar="LABEL", help="make an API token for an existing user and print it")
    ap.add_argument("--list", action="store_true", help="list the users")
    a = ap.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        store = UserStore(a.db or default_db())
        if a.list:
            for u in store.users():
                print(f"{u.name} {u.role.value}")
            return
        if not a.name:
            ap.error("NAME is needed (or --list)")
        if a.token is not None:
            print(store.new_token(a.name, a.token))
            return
        if a.set_password:
            store.set_password(a.name, _password(a.password_stdin))
            print(f"adduser: new password for {a.name} in {store.path}")
            return
        role = parse_role(a.role)
        store.add_user(a.name, role, _password(a.password_stdin))
        print(f"adduser: {a.name} ({role.value}) added to {store.path}")
    except UserError as err:
        print(f"adduser: {err}", file=sys.stderr)
        raise SystemExit(2)
    except (KeyboardInterrupt, EOFError):
        raise SystemExit(130)
