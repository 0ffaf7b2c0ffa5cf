"""A roscore of a test's (or a bench's, or make bags') own on a free port, and real nodes started against it.

Every process is started in its own session and stopped with `mailbot_sim.processes.stop_process`
(SIGINT to the group, then harder), so nothing a test starts outlives it.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import threading
import xmlrpc.client
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator, List, Optional
from xml.sax.saxutils import quoteattr

from mailbot_sim.processes import free_port, master_is_up, stop_process, wait_for

from .leftovers import kill_marked, marked_env

REPO_ROOT = Path(__file__).resolve().parents[3]


def _dies_with_us(cmd: List[str]) -> List[str]:
    """`cmd` under `setpriv --pdeathsig SIGTERM`: a pytest killed hard (a timeout's SIGKILL) runs no
    teardown, and its roscore and nodes would live on; the kernel ends them with it instead. Only from
    the main thread: the signal comes when the forking *thread* ends, and a helper thread ends early."""
    if threading.current_thread() is not threading.main_thread() or not shutil.which("setpriv"):
        return list(cmd)
    return ["setpriv", "--pdeathsig", "SIGTERM", "--", *cmd]


class RosMaster:
    """A roscore of this test session's own, on a free port."""

    def __init__(self, log_dir: Path) -> None:
        self.port = free_port()
        self.uri = f"http://localhost:{self.port}/"
        self.log_dir = log_dir
        self.env = dict(os.environ, ROS_MASTER_URI=self.uri, ROS_HOSTNAME="localhost",
                        ROS_HOME=os.environ.get("ROS_HOME", str(REPO_ROOT / ".ros_home")))
        self.env.pop("ROS_IP", None)
        self._log = open(log_dir / f"roscore-{self.port}.log", "wb")
        self.proc = subprocess.Popen(_dies_with_us(["roscore", "-p", str(self.port)]), env=self.env,
                                     stdout=self._log, stderr=subprocess.STDOUT,
                                     start_new_session=True)
        self._wait_up()

    def _wait_up(self, timeout: float = 20.0) -> None:
        wait_for(lambda: self.proc.poll() is not None or master_is_up(self.uri), timeout, period=0.1)
        if self.proc.poll() is not None:
            raise RuntimeError(f"roscore on port {self.port} exited with {self.proc.returncode}; "
                               f"see {self._log.name}")
        if not master_is_up(self.uri):
            raise RuntimeError(f"roscore on port {self.port} did not answer within {timeout} s")

    def stop(self) -> None:
        stop_process(self.proc)
        self._log.close()


class NodeLauncher:
    """Starts real nodes (`rosrun`, `roslaunch` or any command) against a master; stops them all."""

    def __init__(self, master: RosMaster, log_dir: Path) -> None:
        self.master = master
        self.log_dir = log_dir
        self.procs: List[subprocess.Popen] = []
        # the master is the session's: what the nodes of one test leave on its parameter server
        # (a rosrun's private `_param:=`, a launch file's params) must not reach the next test's
        # node of the same name
        self._params_before = set(self._param_names())

    def _param_names(self) -> List[str]:
        code, _, names = xmlrpc.client.ServerProxy(self.master.uri).getParamNames("/pytest")
        return names if code == 1 else []

    def run(self, *cmd: str, name: Optional[str] = None, env: Optional[dict] = None,
            stdin=None) -> subprocess.Popen:
        label = name or Path(cmd[1] if cmd[0] in ("rosrun", "roslaunch") and len(cmd) > 2 else cmd[0]).name
        log = open(self.log_dir / f"{label}-{len(self.procs)}.log", "wb")
        # a value None takes the variable out (ROS_HOSTNAME, which would win over a test's ROS_IP)
        full_env = {k: v for k, v in dict(self.master.env, **(env or {})).items() if v is not None}
        proc = subprocess.Popen(_dies_with_us(list(cmd)), env=full_env, stdout=log, stderr=subprocess.STDOUT,
                                stdin=stdin, start_new_session=True)
        proc.log_path = Path(log.name)  # type: ignore[attr-defined]
        log.close()
        self.procs.append(proc)
        return proc

    def rosrun(self, pkg: str, node: str, *args: str, **params) -> subprocess.Popen:
        """`rosrun pkg node args _param:=value ...`; params are private (~name)."""
        param_args = [f"_{k}:={v}" for k, v in params.items()]
        return self.run("rosrun", pkg, node, *args, *param_args, name=node)

    def stop(self, proc: subprocess.Popen) -> int:
        stop_process(proc)
        return proc.returncode

    def stop_all(self) -> None:
        for proc in reversed(self.procs):
            stop_process(proc)
        master = xmlrpc.client.ServerProxy(self.master.uri)
        for name in set(self._param_names()) - self._params_before:
            master.deleteParam("/pytest", name)   # gone already: an error code, not an exception


def messages_received(rospy, node, topic):
    """How many messages `node` has read off its connections of `topic` (its getBusStats).

    rospy counts a message just before it runs the subscriber's callback, on the same thread: a
    count that has grown is the event "the node got it", with no clock in it.
    """
    import rosgraph
    uri = rosgraph.Master(rospy.get_name()).lookupNode(node)
    code, _, (_, subscriptions, _) = xmlrpc.client.ServerProxy(uri).getBusStats(rospy.get_name())
    assert code == 1
    return sum(n for name, conns in subscriptions if name == topic for _, _, n, _, _ in conns)


@contextmanager
def own_graph(log_dir: Path) -> Iterator[NodeLauncher]:
    """A master of the caller's own and a launcher of nodes against it, for graphs that set global
    params (sim.launch's /use_sim_time) the session's master must not keep. Everything started is
    marked (`launcher.mark`); what outlives the stop (roslaunch's nodes, in sessions of their own)
    is killed, and os.environ is given back as it was."""
    env, mark = marked_env()
    saved = dict(os.environ)
    os.environ.update(env)
    master = RosMaster(log_dir)
    launcher = NodeLauncher(master, log_dir)
    launcher.mark = mark  # type: ignore[attr-defined]
    try:
        yield launcher
    finally:
        launcher.stop_all()
        master.stop()
        kill_marked(mark)
        os.environ.clear()
        os.environ.update(saved)


def node_pid(master_uri: str, name: str) -> Optional[int]:
    """The pid of the node the master knows as `name`; None when it knows none or the node is gone."""
    code, _, uri = xmlrpc.client.ServerProxy(master_uri).lookupNode("/test", name)
    if code != 1:
        return None
    try:
        return xmlrpc.client.ServerProxy(uri).getPid("/test")[2]
    except OSError:   # the node is gone, the master does not know yet
        return None


ROBOT_ARGS = {"agent_name": "mailbot1", "start": "post4", "battery": "0.95", "rate_factor": "3",
              "floor_texture": "false"}


def _args(values: dict, indent: str) -> str:
    return "".join(f"\n{indent}<arg name={quoteattr(k)} value={quoteattr(str(v))}/>" for k, v in values.items())


def one_robot_launch(dispatcher: Optional[dict] = None, extra: str = "", **robot: str) -> str:
    """A launch file: mailbot1, the whole sim.launch graph in /mailbot1 (ROBOT_ARGS: at post4, nearly
    charged, x3, a plain floor; `robot` adds or overrides sim.launch args), with dispatcher.launch
    given these args (None: no dispatcher) and `extra` launch XML."""
    server = "" if dispatcher is None else (f'\n  <include file="$(find mailbot_service)/launch/dispatcher.launch">'
                                            f'{_args(dispatcher, "    ")}\n  </include>')
    return (f'<launch>\n  <group ns="mailbot1">\n    <include file="$(find mailbot_agent)/launch/sim.launch">'
            f'{_args(dict(ROBOT_ARGS, **robot), "      ")}\n    </include>\n  </group>{server}{extra}\n</launch>\n')
