"""The workspace installed, not only run from the source tree: `catkin_make install` into a prefix of
its own, then everything from that install space alone (no devel space, no source tree on the paths).

Built with a build directory of its own so catkin_ws/build and catkin_ws/devel are left as they are.
The shell that uses the install space has only the project's venv (for the PyPI packages) and the
install's setup.bash: maps, programs and launch files must come from the installed package shares.
"""
import os
import shlex
import subprocess
import sys
import xmlrpc.client
from pathlib import Path

import pytest

from mailbot_sim.processes import free_port, master_is_up, stop_process, wait_for

REPO = Path(__file__).resolve().parents[1]
VENV = Path(os.environ.get("VIRTUAL_ENV", sys.prefix))   # the project's venv: the PyPI packages, nothing of the tree
PACKAGES = ["jasonpy", "mailbot_perception", "mailbot_agent", "mailbot_actions", "create_driver", "mailbot_sim",
            "mailbot_report", "mailbot_service"]
SIM_NODES = {"/mailbot_sim": "mailbot_sim", "/create_driver": "create_driver", "/sensor_node": "mailbot_perception",
             "/navigator": "mailbot_perception", "/map_markers": "mailbot_perception",
             "/battery_translator": "mailbot_perception", "/action_translator": "mailbot_actions",
             "/reasoner": "mailbot_agent"}

pytestmark = pytest.mark.timeout(240)


class InstallSpace:
    def __init__(self, root: Path) -> None:
        self.root = root
        self.prefix = root / "install"
        self.env = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root"),
                    "ROS_HOME": str(root / "ros_home"), "ROS_HOSTNAME": "localhost"}

    def command(self, cmd: str) -> list:
        """`cmd` in a shell that has sourced the venv and the install space, and nothing of the source tree."""
        prelude = (f". {shlex.quote(str(VENV / 'bin' / 'activate'))} && set +u && "
                   f". {shlex.quote(str(self.prefix / 'setup.bash'))} && cd /")
        return ["bash", "-c", f"{prelude} && exec {cmd}"]

    def run(self, cmd: str, **env) -> subprocess.CompletedProcess:
        return subprocess.run(self.command(cmd), env=dict(self.env, **env), capture_output=True, text=True,
                              timeout=120)

    def start(self, cmd: str, log: Path, **env) -> subprocess.Popen:
        with open(log, "wb") as out:
            return subprocess.Popen(self.command(cmd), env=dict(self.env, **env), stdout=out,
                                    stderr=subprocess.STDOUT, start_new_session=True)


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> InstallSpace:
    assert (VENV / "bin" / "activate").is_file(), f"run the tests in the project's environment (source env.bash), not {VENV}"
    root = tmp_path_factory.mktemp("install_space")
    # a shell without the devel space, so the install space chains to nothing of the source tree
    build = (f". {shlex.quote(str(VENV / 'bin' / 'activate'))} && cd {shlex.quote(str(REPO / 'catkin_ws'))} && "
             f"catkin_make -DPYTHON_EXECUTABLE={VENV}/bin/python3 --build {root}/build "
             f"-DCATKIN_DEVEL_PREFIX={root}/devel -DCMAKE_INSTALL_PREFIX={root}/install install")
    res = subprocess.run(["bash", "-c", build], env={"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root")},
                         capture_output=True, text=True, timeout=200)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    space = InstallSpace(root)
    (root / "ros_home").mkdir()
    return space


def test_the_packages_import_from_the_install_space_only(installed):
    probe = ("import sys, importlib; "
             f"print('\\n'.join(importlib.import_module(p).__file__ for p in {PACKAGES!r})); "
             "print('\\n'.join('path ' + p for p in sys.path))")
    res = installed.run(f"python3 -c {shlex.quote(probe)}")
    assert res.returncode == 0, res.stderr
    files = [line for line in res.stdout.splitlines() if not line.startswith("path ")]
    site = installed.prefix / "lib" / "python3" / "dist-packages"
    assert [Path(f) for f in files] == [site / p / "__init__.py" for p in PACKAGES]
    paths = [line[5:] for line in res.stdout.splitlines() if line.startswith("path ")]
    assert not [p for p in paths if p.startswith(str(REPO / "catkin_ws")) or p.startswith(str(REPO / "test"))]


def test_data_files_are_found_in_the_installed_shares(installed):
    probe = ("from mailbot_perception.maps import default_map_path; from mailbot_sim import mission; "
             "print(default_map_path()); print(mission.sim_launch()); print(mission.MissionSpec().asl)")
    res = installed.run(f"python3 -c {shlex.quote(probe)}")
    assert res.returncode == 0, res.stderr
    share = installed.prefix / "share"
    assert [Path(p) for p in res.stdout.split()] == [share / "mailbot_perception" / "maps" / "analogue.yaml",
                                                     share / "mailbot_agent" / "launch" / "sim.launch",
                                                     share / "mailbot_agent" / "asl" / "mailbot.asl"]
    for p in res.stdout.split():
        assert Path(p).is_file() and not Path(p).is_symlink()


def test_check_map_and_check_asl_run_from_the_install_space(installed):
    share = installed.prefix / "share"
    res = installed.run(f"rosrun mailbot_perception check_map {share}/mailbot_perception/maps/analogue.yaml")
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith("analogue: 5 posts, 4 edges, docks post5")
    res = installed.run(f"rosrun jasonpy check_asl {share}/mailbot_agent/asl/mailbot.asl")
    assert res.returncode == 0, res.stderr
    assert "plans" in res.stdout
    res = installed.run(f"rosrun mailbot_perception check_map {share}/mailbot_perception/maps/nope.yaml")
    assert res.returncode == 1 and "cannot read map" in res.stderr


def node_pid(uri: str, node: str) -> int:
    _, _, node_uri = xmlrpc.client.ServerProxy(uri).lookupNode("/pytest", node)
    return xmlrpc.client.ServerProxy(node_uri).getPid("/pytest")[2]


def registered(uri: str) -> set:
    try:
        _, _, (pubs, subs, services) = xmlrpc.client.ServerProxy(uri).getSystemState("/pytest")
    except OSError:
        return set()
    return {node for _, names in pubs + subs + services for node in names}


def session_members(proc: subprocess.Popen) -> list:
    return subprocess.run(["ps", "-o", "pid=", "-s", str(proc.pid)], capture_output=True, text=True).stdout.split()


def test_the_installed_sim_launch_brings_the_graph_up_and_down(installed):
    port = free_port()
    uri = f"http://localhost:{port}/"
    core = installed.start(f"roscore -p {port}", installed.root / "roscore.log", ROS_MASTER_URI=uri)
    launch = None
    try:
        assert wait_for(lambda: master_is_up(uri), timeout=30), "roscore did not come up"
        launch = installed.start("roslaunch mailbot_agent sim.launch", installed.root / "sim_launch.log",
                                 ROS_MASTER_URI=uri)
        up = wait_for(lambda: set(SIM_NODES) <= registered(uri), timeout=120, period=0.5)
        log = (installed.root / "sim_launch.log").read_text()
        assert up, f"nodes up: {sorted(registered(uri))}; launch log: {log[-3000:]}"
        share = installed.prefix / "share"
        summary = xmlrpc.client.ServerProxy(uri).getParam("/pytest", "/mailbot/map_summary")[2]
        assert summary.startswith("analogue: 5 posts")   # check_map passed on the installed default map
        # the launch file's default map is the installed one, and that is what the nodes were given
        map_param = xmlrpc.client.ServerProxy(uri).getParam("/pytest", "/navigator/map")[2]
        assert map_param == str(share / "mailbot_perception" / "maps" / "analogue.yaml")
        for node, pkg in SIM_NODES.items():   # each node runs the installed executable
            cmdline = Path(f"/proc/{node_pid(uri, node)}/cmdline").read_bytes().split(b"\0")
            assert str(installed.prefix / "lib" / pkg / node.lstrip("/")).encode() in cmdline, (node, cmdline)
    finally:
        if launch is not None:
            stop_process(launch)
        stop_process(core)
    assert launch.returncode is not None and core.returncode is not None
    assert session_members(launch) == [] and session_members(core) == []


def test_every_node_script_is_installed(installed):
    for pkg in PACKAGES:
        scripts = sorted(p.name for p in (REPO / "catkin_ws" / "src" / pkg / "nodes").iterdir())
        installed_scripts = sorted(p.name for p in (installed.prefix / "lib" / pkg).iterdir() if p.is_file())
        assert scripts and installed_scripts == scripts, pkg


def test_the_installed_rviz_launch_uses_the_installed_view(installed):
    # --args prints the node's command line without starting it (no display needed beyond the variable)
    res = installed.run("roslaunch --args /rviz mailbot_agent rviz.launch", DISPLAY=":99")
    assert res.returncode == 0, res.stderr
    config = installed.prefix / "share" / "mailbot_agent" / "launch" / "mailbot.rviz"
    assert f"-d {config}" in res.stdout and config.is_file()
