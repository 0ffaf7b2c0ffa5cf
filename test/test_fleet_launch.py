"""launch/fleet_sim.launch as roslaunch reads it (no master): one sim node, a robot graph per
namespace with the agent named after it, the dispatcher with the fleet, the traffic manager unless
traffic:=false, the web server with web:=true."""
import subprocess
from pathlib import Path

import pytest
import yaml

LAUNCH = Path(__file__).resolve().parents[1] / "launch" / "fleet_sim.launch"


def _roslaunch(flag, *args, path=LAUNCH):
    res = subprocess.run(["roslaunch", flag, str(path), *args], capture_output=True, text=True, timeout=180)
    assert res.returncode == 0, res.stderr
    return res.stdout


@pytest.mark.parametrize("robots", [1, 3])
def test_each_robot_has_its_graph_in_its_namespace_and_the_dispatcher_knows_the_fleet(robots):
    names = [f"mailbot{k + 1}" for k in range(robots)]
    nodes = _roslaunch("--nodes", f"robots:={robots}").split()
    assert nodes.count("/mailbot_sim") == 1 and "/dispatcher" in nodes and "/traffic_manager" in nodes
    assert "/web" not in nodes
    for name in names:
        assert {f"/{name}/reasoner", f"/{name}/create_driver", f"/{name}/sensor_node", f"/{name}/navigator"} <= set(nodes)
    assert not [n for n in nodes if n.startswith(f"/mailbot{robots + 1}/")]
    params = yaml.safe_load(_roslaunch("--dump-params", f"robots:={robots}"))
    assert params["/dispatcher/robots"] == names and params["/mailbot_sim/robots"] == robots
    # the battery check at the simulated Create's own drain (the node's 0.02 sends robots to charge)
    assert params["/dispatcher/drain_per_cost"] == 0.005
    for name in names:
        assert params[f"/{name}/reasoner/agent_name"] == name
        assert params[f"/{name}/create_driver/dev"].endswith(f"/{name}/create2")
        assert params[f"/{name}/create_driver/odom_frame"] == f"{name}/odom"
        assert params[f"/{name}/navigator/traffic"] == "/traffic_manager"
        # set once per launch, so a respawned node (not the launch) resumes where it was
        assert params[f"/{name}/navigator/resume"] == params[f"/{name}/sensor_node/resume"] == ""


def test_traffic_false_starts_no_traffic_manager_and_no_navigator_asks_one():
    nodes = _roslaunch("--nodes", "robots:=2", "traffic:=false").split()
    assert "/traffic_manager" not in nodes and "/dispatcher" in nodes
    params = yaml.safe_load(_roslaunch("--dump-params", "robots:=2", "traffic:=false"))
    assert params["/mailbot1/navigator/traffic"] == params["/mailbot2/navigator/traffic"] == ""


@pytest.mark.parametrize("launch,args", [("fleet_sim.launch", ["robots:=3"]),
                                         ("fleet.launch", ["robots:=[mailbot1, mailbot2, mailbot3]"])])
def test_web_true_starts_the_web_server_outside_the_robots_namespaces_for_the_whole_fleet(launch, args):
    path = LAUNCH.parent / launch
    nodes = _roslaunch("--nodes", *args, "web:=true", "web_port:=8099", path=path).split()
    assert "/web" in nodes and "/dispatcher" in nodes and "/traffic_manager" in nodes
    params = yaml.safe_load(_roslaunch("--dump-params", *args, "web:=true", "web_port:=8099", path=path))
    # no ~robots of its own: the web server reads the dispatcher's, the whole fleet
    assert params["/web/port"] == 8099 and "/web/robots" not in params
    assert params["/dispatcher/robots"] == ["mailbot1", "mailbot2", "mailbot3"]


def test_every_robots_reasoner_is_respawned_under_the_dispatcher(monkeypatch):
    # roslaunch's --dump-params does not show respawn; the launch file as roslaunch reads it does (its
    # loader takes the launch's name:=value args from sys.argv)
    import sys
    from roslaunch.config import load_config_default
    monkeypatch.setattr(sys, "argv", ["roslaunch", "robots:=3"])
    config = load_config_default([str(LAUNCH)], None, verbose=False)
    reasoners = [n for n in config.nodes if n.type == "reasoner"]
    assert len(reasoners) == 3 and all(n.respawn and not n.required for n in reasoners)
    assert all(n.respawn for n in config.nodes if n.name == "dispatcher")
