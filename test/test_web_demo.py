"""`make demo WEB=1` (scripts/demo_web.py) end to end: the simulator, the dispatcher and the web server
on a master of the demo's own; it prints the URL and a demo login, that login works and sees the
robot, and Ctrl-C stops everything it started."""
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mailbot_sim.processes import free_port
from mailbot_testing.leftovers import kill_marked, marked_env, marked_processes

REPO = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.timeout(600)


def test_make_demo_web_prints_a_url_and_a_login_that_work_and_ctrl_c_stops_everything(tmp_path):
    import httpx
    env, mark = marked_env()
    port, ros_port = free_port(), free_port()
    demo = subprocess.Popen([sys.executable, str(REPO / "scripts" / "demo_web.py"), "--port", str(port),
                             "--ros-port", str(ros_port), "--out", str(tmp_path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        lines = [demo.stdout.readline() for _ in range(3)]
        url = re.search(r"the mail service on the web: (http://\S+)/", lines[0])
        login = re.search(r"log in as staff / (\S+) .* operator / (\S+) ", lines[1])
        assert url and login, lines + [demo.stderr.read() if demo.poll() is not None else ""]
        assert url.group(1) == f"http://127.0.0.1:{port}"
        with httpx.Client(base_url=url.group(1), timeout=20) as client:
            csrf = re.search(r'name="csrf" value="([^"]+)"', client.get("/login").text).group(1)
            assert client.post("/login", data={"name": "operator", "password": login.group(2),
                                               "csrf": csrf}).status_code == 303
            assert client.get("/api/me").json()["role"] == "operator"
            robots = []
            for _ in range(120):     # the robot's pose comes once the simulator's tf runs
                robots = client.get("/api/robots").json()
                if robots and robots[0]["x"] is not None:
                    break
                time.sleep(0.5)
            assert [r["name"] for r in robots] == ["mailbot1"] and robots[0]["x"] is not None, robots
        demo.send_signal(signal.SIGINT)
        assert demo.wait(timeout=60) == 130
        assert "stopping the simulator, the dispatcher and the server" in demo.stderr.read()
        deadline = time.monotonic() + 30
        while marked_processes(mark) and time.monotonic() < deadline:
            time.sleep(0.5)
        assert marked_processes(mark) == []
    finally:
        if demo.poll() is None:
            demo.kill()
        kill_marked(mark)
