"""Every node of the workspace stops on SIGINT (roslaunch's and a terminal's stop) once it is up: exit 0,
its last log line names the signal, no traceback. (SIGTERM takes the same path: mailbot_common's tests
and the sim node's.)"""
import os
import signal
import xmlrpc.client
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

NODES = [  # (package, node, params); mailbot_sim has tests of its own (test_sim_node_stop.py)
    ("mailbot_perception", "battery_translator", {}),
    ("mailbot_perception", "navigator", {"map": REPO / "maps" / "analogue.yaml"}),
    ("mailbot_perception", "map_markers", {"map": REPO / "maps" / "analogue.yaml"}),
    ("mailbot_perception", "sensor_node", {"map": REPO / "maps" / "analogue.yaml"}),
    ("mailbot_actions", "action_translator", {}),
    ("mailbot_agent", "reasoner", {"asl": REPO / "asl" / "mailbot.asl"}),
    ("create_driver", "create_driver", {"dev": "/nonexistent/create2"}),   # retrying a port that is not there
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
    assert proc.poll() is None, proc.log_path.read_text()
    os.killpg(proc.pid, sig)
    proc.wait(timeout=30)   # a failure bound only
    log = proc.log_path.read_text()
    assert proc.returncode == 0, log
    assert log.strip().splitlines()[-1].endswith(f"{node}: stopped by {sig.name}"), log[-2000:]
    assert "Traceback" not in log
