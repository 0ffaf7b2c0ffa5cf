"""A robot's reasoner killed with kill -9 on the way and respawned (sim.launch respawn_reasoner:=true):
its new agent has lost its beliefs; the dispatcher sees the new process at the master and sends it its
request again, with `tell haveMail` since the mail was on board. One simulated robot, a real master."""
import os
import signal
import subprocess
import xmlrpc.client

import pytest

from mailbot_service.model import State
from mailbot_service.store import RequestStore
from mailbot_sim.processes import wait_for
from mailbot_testing.leftovers import marked_env, marked_processes
from mailbot_testing.ros_graph import NodeLauncher, RosMaster

pytestmark = pytest.mark.timeout(600)

LAUNCH = """<launch>
  <group ns="mailbot1">
    <include file="$(find mailbot_agent)/launch/sim.launch">
      <arg name="agent_name" value="mailbot1"/>
      <arg name="start" value="post4"/>
      <arg name="battery" value="0.95"/>
      <arg name="rate_factor" value="3"/>
      <arg name="floor_texture" value="false"/>
      <arg name="respawn_reasoner" value="true"/>
    </include>
  </group>
  <include file="$(find mailbot_service)/launch/dispatcher.launch">
    <arg name="db" value="{db}"/>
  </include>
</launch>
"""


@pytest.fixture
def graph(tmp_path):
    """A master of this test's own (sim.launch sets /use_sim_time on it) and a launcher of nodes."""
    env, mark = marked_env()
    saved = dict(os.environ)
    os.environ.update(env)
    master = RosMaster(tmp_path)
    launcher = NodeLauncher(master, tmp_path)
    try:
        yield launcher
    finally:
        launcher.stop_all()
        master.stop()
        for p in marked_processes(mark):   # what roslaunch started in sessions of its own
            try:
                os.kill(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        os.environ.clear()
        os.environ.update(saved)


def node_pid(graph, name):
    code, _, uri = xmlrpc.client.ServerProxy(graph.master.uri).lookupNode("/test", name)
    if code != 1:
        return None
    try:
        return xmlrpc.client.ServerProxy(uri).getPid("/test")[2]
    except OSError:   # the node is gone, the master does not know yet
        return None


def _request(db, rid):
    return RequestStore(db).get(rid)


def test_a_reasoner_killed_with_the_mail_on_board_is_sent_its_request_again_and_delivers(graph, tmp_path):
    db = tmp_path / "requests.db"
    launch = tmp_path / "fleet.launch"
    launch.write_text(LAUNCH.format(db=db))
    graph.run("roslaunch", str(launch), name="fleet")
    asked = subprocess.run(["rosrun", "mailbot_service", "mail", "--timeout", "60", "request", "post1", "post4"],
                           env=graph.master.env, capture_output=True, text=True, timeout=90)
    assert asked.returncode == 0, asked.stderr
    assert wait_for(lambda: (_request(db, 1) or None) and _request(db, 1).state is State.CARRYING, 300), \
        _request(db, 1)
    first = node_pid(graph, "/mailbot1/reasoner")
    assert first
    os.kill(first, signal.SIGKILL)       # no clean-up of any kind; roslaunch respawns it
    assert wait_for(lambda: node_pid(graph, "/mailbot1/reasoner") not in (None, first), 60)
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
