"""Every node of the workspace stops on SIGINT (roslaunch's and a terminal's stop) once it is up: exit 0,
its last log line names the signal, no traceback. The simulator also while it publishes to subscribers,
at several points of its loop and on SIGTERM, with its clean-up done (its virtual Create's port gone)."""
import itertools
import os
import signal
import xmlrpc.client
from pathlib import Path

import pytest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image
from std_msgs.msg import UInt8MultiArray

REPO = Path(__file__).resolve().parents[1]

NODES = [  # (package, node, params); mailbot_sim below, with subscribers
    ("mailbot_perception", "battery_translator", {}),
    ("mailbot_perception", "navigator", {"map": REPO / "maps" / "analogue.yaml"}),
    ("mailbot_perception", "map_markers", {"map": REPO / "maps" / "analogue.yaml"}),
    ("mailbot_perception", "sensor_node", {"map": REPO / "maps" / "analogue.yaml"}),
    ("mailbot_actions", "action_translator", {}),
    ("mailbot_perception", "hazard_translator", {}),
    ("mailbot_actions", "signals", {}),
    ("mailbot_agent", "reasoner", {"asl": REPO / "asl" / "mailbot.asl"}),
    ("create_driver", "create_driver", {"dev": "/nonexistent/create2"}),   # retrying a port that is not there
    ("mailbot_service", "traffic_manager", {"map": REPO / "maps" / "analogue.yaml"}),
]


def registered(uri: str, name: str) -> bool:
    _, _, (pubs, subs, _) = xmlrpc.client.ServerProxy(uri).getSystemState("/t")
    return any(name in names for _, names in pubs + subs)


@pytest.mark.parametrize("pkg,node,params", NODES, ids=[n for _, n, _ in NODES])
def test_a_node_stops_on_sigint(nodes, wait, pkg, node, params):
    ns, sig = f"/stop_{node}", signal.SIGINT
    proc = nodes.rosrun(pkg, node, f"__ns:={ns}", **params)
    assert wait(lambda: registered(nodes.master.uri, f"{ns}/{node}") or proc.poll() is not None, 60), \
        proc.log_path.read_text()
    signal_and_check(proc, sig, node)


def signal_and_check(proc, sig: signal.Signals, node: str) -> None:
    assert proc.poll() is None, proc.log_path.read_text()
    os.killpg(proc.pid, sig)
    proc.wait(timeout=30)   # a failure bound only
    log = proc.log_path.read_text()
    assert proc.returncode == 0, log
    assert log.strip().splitlines()[-1].endswith(f"{node}: stopped by {sig.name}"), log[-2000:]
    assert "Traceback" not in log


_sim_ns = itertools.count()


# Several points of the loop: just after the first tick, and well into the run.
@pytest.mark.parametrize("sig,ticks", [(signal.SIGINT, 1), (signal.SIGINT, 400), (signal.SIGTERM, 150)])
def test_the_sim_node_stops_on_a_signal_with_its_subscribers_connected(nodes, rospy_node, wait, sig, ticks):
    ns = f"/simstop{next(_sim_ns)}"
    clock = []
    subs = [rospy_node.Subscriber("/clock", Clock, clock.append, queue_size=1000),
            rospy_node.Subscriber(f"{ns}/line_sensor/raw", UInt8MultiArray, lambda m: None, queue_size=10),
            rospy_node.Subscriber(f"{ns}/camera/image_raw", Image, lambda m: None, queue_size=2)]
    try:
        proc = nodes.rosrun("mailbot_sim", "mailbot_sim", f"__ns:={ns}", rate_factor=5, max_tick_hz=1000)
        assert wait(lambda: len(clock) >= ticks or proc.poll() is not None, 60), proc.log_path.read_text()
        port = rospy_node.get_param(f"{ns}/create_driver/dev")
        assert os.path.lexists(port)
        signal_and_check(proc, sig, "mailbot_sim")
        assert not os.path.lexists(port)
    finally:
        for s in subs:
            s.unregister()
