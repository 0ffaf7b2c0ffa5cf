"""launch/fleet_sim.launch as roslaunch reads it (no master): one sim node, a robot graph per
namespace with the agent named after it, the dispatcher with the fleet, the traffic manager only
with traffic:=true."""
import subprocess
from pathlib import Path

import pytest
import yaml

LAUNCH = Path(__file__).resolve().parents[1] / "launch" / "fleet_sim.launch"


def _roslaunch(flag, *args):
    res = subprocess.run(["roslaunch", flag, str(LAUNCH), *args], capture_output=True, text=True, timeout=180)
    assert res.returncode == 0, res.stderr
    return res.stdout


@pytest.mark.parametrize("robots", [1, 3])
def test_each_robot_has_its_graph_in_its_namespace_and_the_dispatcher_knows_the_fleet(robots):
    names = [f"mailbot{k + 1}" for k in range(robots)]
    nodes = _roslaunch("--nodes", f"robots:={robots}").split()
    assert nodes.count("/mailbot_sim") == 1 and "/dispatcher" in nodes and "/traffic_manager" not in nodes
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
        assert f"/{name}/navigator/traffic" not in params


def test_traffic_true_starts_the_traffic_manager_and_points_every_navigator_at_it():
    nodes = _roslaunch("--nodes", "robots:=2", "traffic:=true").split()
    assert "/traffic_manager" in nodes
    params = yaml.safe_load(_roslaunch("--dump-params", "robots:=2", "traffic:=true"))
    assert params["/mailbot1/navigator/traffic"] == params["/mailbot2/navigator/traffic"] == "/traffic_manager"
