"""A robot's reasoner killed with kill -9 on the way and respawned (sim.launch respawn_reasoner:=true):
its new agent has lost its beliefs; the dispatcher sees the new process at the master and sends it its
request again, with `tell haveMail` since the mail was on board. A robot gone silent (its whole graph
frozen with SIGSTOP) for ~robot_timeout is marked lost; with the mail on board its request waits for
it, and when it reports again it is asked and goes on. One simulated robot, a real master."""
import os
import signal
import subprocess

import pytest

from mailbot_service.model import State
from mailbot_service.store import RequestStore
from mailbot_sim.processes import wait_for
from mailbot_testing.leftovers import marked_processes
from mailbot_testing.ros_graph import node_pid, one_robot_launch, own_graph

pytestmark = pytest.mark.timeout(600)


@pytest.fixture
def graph(tmp_path):
    """A master of this test's own (sim.launch sets /use_sim_time on it) and a launcher of nodes."""
    with own_graph(tmp_path) as launcher:
        yield launcher


def _request(db, rid):
    return RequestStore(db).get(rid)


def start_carrying(graph, tmp_path, db, timeout):
    """The robot and the dispatcher up, request 1 (post1 -> post4) asked for and its mail on board."""
    launch = tmp_path / "fleet.launch"
    launch.write_text(one_robot_launch(dispatcher={"db": db, "robot_timeout": timeout}, respawn_reasoner="true"))
    graph.run("roslaunch", str(launch), name="fleet")
    asked = subprocess.run(["rosrun", "mailbot_service", "mail", "--timeout", "60", "request", "post1", "post4"],
                           env=graph.master.env, capture_output=True, text=True, timeout=90)
    assert asked.returncode == 0, asked.stderr
    assert wait_for(lambda: (_request(db, 1) or None) and _request(db, 1).state is State.CARRYING, 300), \
        _request(db, 1)


def robot_processes(graph, ns="/mailbot1/"):
    """The processes roslaunch started in the robot's namespace (the whole robot, simulator included)."""
    found = []
    for p in marked_processes(graph.mark):
        try:
            environ = open(f"/proc/{p.pid}/environ", "rb").read().split(b"\0")
        except OSError:
            continue
        if any(e.rstrip(b"/") == f"ROS_NAMESPACE={ns}".rstrip("/").encode() for e in environ):
            found.append(p.pid)
    return found


def test_a_robot_gone_silent_with_the_mail_on_board_is_lost_then_asked_and_delivers(graph, tmp_path):
    db = tmp_path / "requests.db"
    start_carrying(graph, tmp_path, db, timeout=4.0)
    frozen = robot_processes(graph)
    assert len(frozen) >= 8, [p.command for p in marked_processes(graph.mark)]         # the simulator, the driver, the sensors, the reasoner...
    for pid in frozen:
        os.kill(pid, signal.SIGSTOP)
    try:
        assert wait_for(lambda: any("(lost); the mail is on board: waiting for it to report again" in t.reason
                                    for t in _request(db, 1).history), 60), _request(db, 1).history
    finally:
        for pid in frozen:
            os.kill(pid, signal.SIGCONT)
    assert wait_for(lambda: _request(db, 1).state in (State.DELIVERED, State.FAILED, State.CANCELLED), 300), \
        _request(db, 1)
    done = _request(db, 1)
    assert done.state is State.DELIVERED and done.robot == "mailbot1", done.history
    reasons = [t.reason for t in done.history]
    lost = next(i for i, r in enumerate(reasons) if "(lost)" in r)
    # back, it was asked what it was doing, said it still had the mission, and nothing was sent twice
    assert "mailbot1 reports it is still on it, the mail on board" in reasons[lost:], reasons
    assert not [r for r in reasons if r.startswith("re-sent")], reasons
    states = [t.state for t in done.history]
    assert states.count(State.DELIVERED) == 1 and states.count(State.ASSIGNED) == 1, done.history


def test_a_reasoner_killed_with_the_mail_on_board_is_sent_its_request_again_and_delivers(graph, tmp_path):
    db = tmp_path / "requests.db"
    launch = tmp_path / "fleet.launch"
    start_carrying(graph, tmp_path, db, timeout=60.0)
    first = node_pid(graph.master.uri, "/mailbot1/reasoner")
    assert first
    os.kill(first, signal.SIGKILL)       # no clean-up of any kind; roslaunch respawns it
    assert wait_for(lambda: node_pid(graph.master.uri, "/mailbot1/reasoner") not in (None, first), 60)
    assert wait_for(lambda: _request(db, 1).state in (State.DELIVERED, State.FAILED, State.CANCELLED), 300), \
        _request(db, 1)
    done = _request(db, 1)
    assert done.state is State.DELIVERED and done.robot == "mailbot1", done.history
    reasons = [t.reason for t in done.history]
    assert "re-sent to mailbot1, which had lost it (the mail is on board)" in reasons, reasons
    states = [t.state for t in done.history]
    assert states.count(State.DELIVERED) == 1 and states.count(State.ASSIGNED) == 1, done.history
    # told it had the mail: it went straight to post4, it did not go back to post1 to collect again
    after = reasons[reasons.index("re-sent to mailbot1, which had lost it (the mail is on board)"):]
    assert not [r for r in after if "collected the mail" in r], reasons
