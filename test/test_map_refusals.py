"""A broken map is refused everywhere it can enter, with file:line on screen and before anything runs.

`roslaunch launch/sim.launch map:=broken.yaml` stops while it reads the launch file (no node process
started, none registered with the master), every node that loads a map exits non-zero saying where
the map is wrong, and `scripts/demo.py` refuses a broken map, a malformed mission or a post that is
not on the map before it starts anything.
"""
import os
import signal
import subprocess
import sys
import xmlrpc.client
from pathlib import Path

import pytest

from mailbot_testing.ros_graph import NodeLauncher, RosMaster

REPO = Path(__file__).resolve().parents[1]

# Three of the kinds in one file: a non-finite number, a name the agent would read as a
# variable, a typo of a key. Each problem has its own line.
BROKEN = ("posts:\n"
          "  - {name: post1, x: .nan, y: 0}\n"
          "  - {name: Lab, x: 1, y: 0}\n"
          "edges:\n"
          "  - {from: post1, to: Lab}\n"
          "dokcs: [post1]\n")


def expected_lines(f: Path):
    return [f"{f}:2: post 'post1': 'x' must be a finite number, not nan",
            f"{f}:3: post 'Lab': 'Lab' is not an AgentSpeak atom",
            f"{f}:5: edge post1-Lab: 'to': 'Lab' is not an AgentSpeak atom",
            f"{f}:6: unknown key 'dokcs' (did you mean 'docks'?)"]


@pytest.fixture
def broken_map(tmp_path) -> Path:
    f = tmp_path / "broken.yaml"
    f.write_text(BROKEN)
    return f


def registered_nodes(uri: str):
    _, _, (pubs, subs, services) = xmlrpc.client.ServerProxy(uri).getSystemState("/pytest")
    return {node for _, names in pubs + subs + services for node in names}


@pytest.fixture
def fresh_master(tmp_path):
    """A master of this test's own: the session's carries the params earlier launches set."""
    master = RosMaster(tmp_path)
    launcher = NodeLauncher(master, tmp_path)
    try:
        yield master, launcher
    finally:
        launcher.stop_all()
        master.stop()


def test_sim_launch_with_a_broken_map_stops_before_any_node_starts(fresh_master, wait, broken_map):
    ros_master, nodes = fresh_master
    assert wait(lambda: "/rosout" in registered_nodes(ros_master.uri), timeout=30)  # the master's own, first
    before = registered_nodes(ros_master.uri)
    launch = nodes.run("roslaunch", str(REPO / "launch" / "sim.launch"), f"map:={broken_map}", name="sim_launch")
    assert launch.wait(timeout=90) != 0
    log = launch.log_path.read_text()
    for line in expected_lines(broken_map):
        assert line in log
    assert "process[" not in log          # roslaunch prints this for every node process it starts
    assert registered_nodes(ros_master.uri) == before
    master = xmlrpc.client.ServerProxy(ros_master.uri)
    assert not master.hasParam("/pytest", "/mailbot/map_summary")[2]
    assert not master.hasParam("/pytest", "/use_sim_time")[2]  # nothing of the launch file was applied


MAP_NODES = [
    ("mailbot_perception", "navigator", {}, 1),
    ("mailbot_perception", "map_markers", {}, 1),
    ("mailbot_perception", "sensor_node", {"line_backend": "topic", "camera": "topic"}, 1),
    ("mailbot_sim", "mailbot_sim", {}, 1),
]


@pytest.mark.parametrize("pkg,node,params,code", MAP_NODES, ids=[n[1] for n in MAP_NODES])
def test_every_node_that_loads_a_map_refuses_a_broken_one(nodes, broken_map, pkg, node, params, code):
    proc = nodes.rosrun(pkg, node, map=str(broken_map), **params)
    assert proc.wait(timeout=60) == code
    log = proc.log_path.read_text()
    for line in expected_lines(broken_map):
        assert line in log


def test_user_interface_refuses_a_broken_map(nodes, broken_map):
    proc = nodes.rosrun("mailbot_agent", "user_interface", "--map", str(broken_map),
                        "--sender", "post1", "--receiver", "post4")
    assert proc.wait(timeout=60) == 2
    log = proc.log_path.read_text()
    for line in expected_lines(broken_map):
        assert line in log


def run_demo(tmp_path, *args):
    """demo.py in a session of its own: after it exits, nothing of that session may be left alive."""
    out = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, str(REPO / "scripts" / "demo.py"), "--out", str(out), *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    left = subprocess.run(["ps", "-o", "pid=", "-s", str(proc.pid)], capture_output=True, text=True).stdout.split()
    return proc.returncode, stdout, stderr, out, left


VALID = "valid posts: post1, post2, post3, post4, post5"


@pytest.mark.parametrize("args,message", [
    (["--mission", "post1-post4"], f"demo: mission 'post1-post4' is not SENDER:RECEIVER (e.g. --mission post1:post4); {VALID}"),
    (["--mission", "post1:"], "demo: mission 'post1:' is not SENDER:RECEIVER"),
    (["--mission", "post1:post9"], f"demo: --mission post1:post9: 'post9' is not a post of map 'analogue'; {VALID}"),
    (["--mission", "post1:post4", "--mission", "lab:post2"], "demo: --mission lab:post2: 'lab' is not a post"),
    (["--dock", "post7"], f"demo: --dock: 'post7' is not a post of map 'analogue'; {VALID}"),
    (["--start", "Post1"], f"demo: --start: 'Post1' is not a post of map 'analogue'; {VALID}"),
], ids=["dash", "no_receiver", "unknown_receiver", "second_mission", "dock", "start"])
def test_demo_refuses_a_bad_mission_before_starting_anything(tmp_path, args, message):
    code, stdout, stderr, out, left = run_demo(tmp_path, *args)
    assert code == 2
    assert len(stderr.strip().splitlines()) == 1 and stderr.startswith(message)
    assert "Traceback" not in stderr
    assert "running" not in stdout and not out.exists() and left == []


def test_demo_refuses_a_broken_map_with_file_line(tmp_path, broken_map):
    code, stdout, stderr, out, left = run_demo(tmp_path, "--map", str(broken_map))
    assert code == 2
    lines = stderr.strip().splitlines()
    assert len(lines) == 4
    for line, expected in zip(lines, expected_lines(broken_map)):
        assert line.startswith(expected)
    assert "running" not in stdout and not out.exists() and left == []


def test_demo_takes_the_dock_from_the_map_it_is_given(tmp_path):
    # tunnels.yaml has no post5: the dock defaults to the map's, so only a wrong post is refused
    code, _, stderr, out, _ = run_demo(tmp_path, "--map", str(REPO / "maps" / "tunnels.yaml"),
                                       "--mission", "mailroom:post4")
    assert code == 2
    assert stderr.startswith("demo: --mission mailroom:post4: 'post4' is not a post of map 'tunnels'; valid posts: ")
    assert "clinic" in stderr and not out.exists()
