"""`scripts/demo.py --robots N` end to end: launch/fleet_sim.launch (one sim, two robots' graphs in
their namespaces, the dispatcher node) on a master of its own, requests through the mail service,
every one delivered exactly once, and nothing left running."""
import subprocess
import sys
from pathlib import Path

import pytest

from mailbot_service.model import State
from mailbot_service.store import RequestStore

REPO = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.timeout(900)


def test_two_robots_serve_two_requests_through_the_dispatcher_each_delivered_once(tmp_path):
    out = tmp_path / "run"
    # posts near mailbot1's start (the mailroom dock): short trips, so the run stays a few minutes
    res = subprocess.run([sys.executable, str(REPO / "scripts" / "demo.py"), "--robots", "2", "--requests", "2",
                          "--posts", "mailroom", "t00", "t01", "t10", "--seed", "2", "--rate-factor", "2",
                          "--timeout", "700", "--out", str(out)],
                         capture_output=True, text=True, timeout=850)
    lines = res.stdout.splitlines()
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-2000:]
    assert lines[-1] == "requests delivered: 2/2"
    # the sim stood paused until both robots' graphs listened: the clock ran only then, before any request
    up = next(i for i, line in enumerate(lines) if "fleet up: the dispatcher and 2 robots' nodes listening" in line)
    assert up < next(i for i, line in enumerate(lines) if "] request 1: " in line), lines
    summaries = [line for line in lines if line.startswith("#") and ", by mailbot" in line]
    assert len(summaries) == 2 and all(": delivered, by mailbot" in s for s in summaries), lines
    # the store the dispatcher node wrote agrees: each request delivered, once, by one robot
    store = RequestStore(out / "requests.db")
    done = store.all()
    assert [r.state for r in done] == [State.DELIVERED, State.DELIVERED]
    for r in done:
        states = [t.state for t in r.history]
        assert states.count(State.DELIVERED) == 1 and r.robot in ("mailbot1", "mailbot2"), r.history
    store.close()


def test_the_fleet_demo_refuses_bad_arguments_before_starting_anything(tmp_path):
    def demo(*args):
        return subprocess.run([sys.executable, str(REPO / "scripts" / "demo.py"), *args, "--out", str(tmp_path)],
                              capture_output=True, text=True, timeout=60)
    assert demo("--robots", "4").returncode == 2
    bad = demo("--robots", "2", "--posts", "t00", "nowhere")
    assert bad.returncode == 2 and "--posts: 'nowhere' is not a post of map 'tunnels'" in bad.stderr
    assert not (tmp_path / "requests.db").exists()
