"""More than one machine, on one computer: each robot's nodes bound to a loopback address of its own
(ROS_IP 127.0.0.2, 127.0.0.3) against the master and fleet.launch's server side on 127.0.0.1.

mailbot2 is the whole sim.launch graph (the simulator as its hardware) in /mailbot2; mailbot3 is a
navigator in /mailbot3 whose post points come from a publisher on its own address, standing at post2.
A request from post4 to post1 makes mailbot2 wait at post3 for mailbot3 (through the traffic manager
on the server), and deliver once mailbot3 has left the tapes."""
import subprocess
import xmlrpc.client
from pathlib import Path

import pytest

from mailbot_service.model import State
from mailbot_service.store import RequestStore
from mailbot_sim.processes import wait_for
from mailbot_testing.ros_graph import own_graph

pytestmark = pytest.mark.timeout(600)
REPO = Path(__file__).resolve().parents[4]
SERVER, ROBOT2, ROBOT3 = "127.0.0.1", "127.0.0.2", "127.0.0.3"


@pytest.fixture
def graph(tmp_path):
    """A master of this test's own (sim.launch sets /use_sim_time on it) and a launcher of nodes."""
    with own_graph(tmp_path) as launcher:
        yield launcher


def on(graph, address):
    """The environment of a machine at `address`: the master by its address, ROS_IP, no ROS_HOSTNAME."""
    return {"ROS_MASTER_URI": f"http://{SERVER}:{graph.master.port}/", "ROS_IP": address, "ROS_HOSTNAME": None}


def node_address(graph, name):
    code, _, uri = xmlrpc.client.ServerProxy(graph.master.uri).lookupNode("/test", name)
    return uri.split("//")[1].rsplit(":", 1)[0] if code == 1 else None


def subscribed(graph, topic):
    code, _, (pubs, subs, _) = xmlrpc.client.ServerProxy(graph.master.uri).getSystemState("/test")
    return code == 1 and any(t == topic and nodes for t, nodes in pubs) and any(t == topic and nodes for t, nodes in subs)


def run(graph, address, *cmd, timeout=60):
    env = {k: v for k, v in dict(graph.master.env, **on(graph, address)).items() if v is not None}
    return subprocess.run(list(cmd), env=env, capture_output=True, text=True, timeout=timeout)


def _state(db, rid):
    r = RequestStore(db).get(rid)
    return r.state if r else None


def test_robots_on_their_own_addresses_join_the_server_and_share_the_tapes(graph, tmp_path):
    db = tmp_path / "requests.db"
    graph.run("roslaunch", str(REPO / "launch" / "fleet.launch"), "robots:=[mailbot2]", f"db:={db}",
              name="server", env=on(graph, SERVER))
    events = tmp_path / "traffic_events.txt"
    with open(events, "w") as out:
        echo = subprocess.Popen(["rostopic", "echo", "-p", "/traffic_manager/events"], stdout=out,
                                stderr=subprocess.STDOUT, start_new_session=True,
                                env={k: v for k, v in dict(graph.master.env, **on(graph, SERVER)).items() if v is not None})
    graph.procs.append(echo)
    # the events are not latched: the echo listens before anything happens (a new process started
    # after it takes longer to come up than the connection takes to be made)
    assert wait_for(lambda: subscribed(graph, "/traffic_manager/events"), 60)
    # mailbot3 stands at post2, on mailbot2's way from post4 to post1
    graph.run("rosrun", "mailbot_perception", "navigator", "__ns:=/mailbot3", "_traffic:=/traffic_manager",
              name="mailbot3_navigator", env=on(graph, ROBOT3))
    graph.run("rostopic", "pub", "-r", "5", "/mailbot3/postPoint", "std_msgs/String", "data: 'postPoint(post2,unknown)'",
              name="mailbot3_post", env=on(graph, ROBOT3))
    assert wait_for(lambda: "grant mailbot3: mailbot3 holds post2" in events.read_text(), 60), events.read_text()
    graph.run("roslaunch", str(REPO / "launch" / "sim.launch"), "agent_name:=mailbot2", "traffic:=/traffic_manager",
              "start:=post4", "battery:=0.95", "rate_factor:=3", "floor_texture:=false",
              name="mailbot2", env=dict(on(graph, ROBOT2), ROS_NAMESPACE="mailbot2"))
    asked = run(graph, SERVER, "rosrun", "mailbot_service", "mail", "--timeout", "60", "request", "post4", "post1")
    assert asked.returncode == 0, asked.stderr
    assert wait_for(lambda: "wait mailbot2: mailbot2 waits: post2 is held by mailbot3" in events.read_text(), 300), \
        (events.read_text(), RequestStore(db).get(1))
    assert _state(db, 1) is State.CARRYING
    # every node registered with the address of its machine
    assert node_address(graph, "/dispatcher") == SERVER and node_address(graph, "/traffic_manager") == SERVER
    assert node_address(graph, "/mailbot2/reasoner") == ROBOT2 and node_address(graph, "/mailbot2/mailbot_sim") == ROBOT2
    assert node_address(graph, "/mailbot3/navigator") == ROBOT3
    # mailbot3 leaves the tapes: its post point stops, and it says so to the manager
    graph.stop(graph.procs[-2])
    left = run(graph, ROBOT3, "rosservice", "call", "/traffic_manager/release", "robot: mailbot3")
    assert left.returncode == 0 and "ok: True" in left.stdout, left.stdout + left.stderr
    assert wait_for(lambda: _state(db, 1) in (State.DELIVERED, State.FAILED, State.CANCELLED), 300), \
        RequestStore(db).get(1)
    done = RequestStore(db).get(1)
    assert done.state is State.DELIVERED and done.robot == "mailbot2", done.history
    text = events.read_text()
    assert "grant mailbot2: mailbot2 may go post3 -> post2" in text
