#!/usr/bin/env python3
"""`make demo WEB=1`: the simulator (one robot, /mailbot1), the dispatcher and the web server; prints
the URL and the demo logins, then serves until Ctrl-C.

The demo's users (staff `staff`, operator `operator`) are made in runs/web-demo/users.db, beside the
demo's request store, with the password printed; a second run reuses them. Everything the launch
started is stopped on Ctrl-C, SIGTERM or a closed terminal.
"""
import argparse
import os
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

from mailbot_sim.processes import master_is_up, stop_process
from mailbot_web.users import Role, UserStore

REPO = Path(__file__).resolve().parents[1]
PASSWORD = "mailbot-demo"


def _up(url: str) -> bool:
    try:
        with urllib.request.urlopen(url + "/login", timeout=2) as r:
            return r.status == 200
    except OSError:
        return False


def _interrupt(signum, frame):
    raise KeyboardInterrupt(signal.Signals(signum).name)


def main(argv=None) -> int:
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, _interrupt)   # as Ctrl-C: through the finally that stops the launch
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--port", type=int, default=8080)
    p.add_argument("--host", default="127.0.0.1", help="0.0.0.0 to reach it from a phone on the network")
    p.add_argument("--rate-factor", type=float, default=3.0)
    p.add_argument("--out", type=Path, default=REPO / "runs" / "web-demo")
    p.add_argument("--ros-port", type=int, default=11411, help="the demo's own master (not 11311)")
    p.add_argument("--once", action="store_true", help="stop once the server answers (a check of the demo)")
    a = p.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    users = UserStore(a.out / "users.db")
    for name, role in (("staff", Role.STAFF), ("operator", Role.OPERATOR)):
        if users.user(name) is None:
            users.add_user(name, role, PASSWORD)
    users.close()
    uri = f"http://localhost:{a.ros_port}"
    if master_is_up(uri):
        print(f"demo: a master already answers at {uri}: --ros-port names another", file=sys.stderr)
        return 2
    env = dict(os.environ, ROS_MASTER_URI=uri, ROS_NAMESPACE="mailbot1")
    cmd = ["roslaunch", "-p", str(a.ros_port), str(REPO / "launch" / "sim.launch"), "agent_name:=mailbot1",
           "web:=true", f"web_port:={a.port}", f"db:={a.out / 'requests.db'}", f"rate_factor:={a.rate_factor}",
           "start:=post4", "battery:=0.95"]
    log = a.out / "launch.log"
    with open(log, "wb") as out:
        launch = subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
    url = f"http://{a.host}:{a.port}"
    try:
        deadline = time.monotonic() + 120
        while not _up(url.replace("0.0.0.0", "127.0.0.1")):
            if launch.poll() is not None or time.monotonic() > deadline:
                print(f"demo: the web server did not come up; see {log}", file=sys.stderr)
                return 1
            time.sleep(0.5)
        print(f"demo: the mail service on the web: {url}/")
        print(f"demo: log in as staff / {PASSWORD} (requests) or operator / {PASSWORD} (robots, minds)")
        print(f"demo: master {uri}, log {log}; Ctrl-C stops everything")
        sys.stdout.flush()
        while not a.once and launch.poll() is None:
            time.sleep(0.5)
        return 0 if a.once or launch.returncode == 0 else 1
    except KeyboardInterrupt:
        print("demo: interrupted; stopping the simulator, the dispatcher and the server", file=sys.stderr)
        return 130
    finally:
        stop_process(launch)


if __name__ == "__main__":
    sys.exit(main())
