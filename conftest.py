"""Shared pytest fixtures: a real ROS master on a free port, real nodes, and cleanup of both.

Every integration test in the project uses these (and nothing else) to talk to ROS, so the rules
live in one place: never port 11311, never a fixed port, every process started is stopped at
teardown (also when the test fails), and ROS_HOME stays inside the repository.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Iterator

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "test" / "support"))  # also without env.bash

from mailbot_sim.processes import free_port, stop_process, terminate_as_interrupt, wait_for  # noqa: F401 (re-exported)
from mailbot_testing.ros_graph import NodeLauncher, RosMaster  # noqa: F401 (re-exported)

REPO = Path(__file__).resolve().parent


def pytest_configure(config) -> None:
    # `kill`, `timeout` or a closed terminal end the session as Ctrl-C does: through every fixture's
    # teardown, so that the masters and nodes it started are stopped, not orphaned.
    terminate_as_interrupt()


# Jason's own traces of the paper's program, kept beside the interpreter's tests
CONFORMANCE = REPO / "catkin_ws" / "src" / "jasonpy" / "test" / "conformance"


@pytest.fixture(scope="session")
def conformance_dir() -> Path:
    return CONFORMANCE


@pytest.fixture(scope="session")
def ros_log_dir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("ros_logs")


@pytest.fixture(scope="session")
def ros_master(ros_log_dir: Path) -> Iterator[RosMaster]:
    """One master for the whole session; this process's rospy talks to it (see `rospy_node`)."""
    master = RosMaster(ros_log_dir)
    os.environ["ROS_MASTER_URI"] = master.uri
    os.environ["ROS_HOSTNAME"] = "localhost"
    try:
        yield master
    finally:
        master.stop()


@pytest.fixture(scope="session")
def rospy_node(ros_master: RosMaster):
    """rospy initialised once in the test process (P11), against the session's master."""
    import rospy
    rospy.init_node("pytest_client", anonymous=True, disable_signals=True)
    yield rospy
    rospy.signal_shutdown("pytest session over")


@pytest.fixture
def nodes(ros_master: RosMaster, ros_log_dir: Path) -> Iterator[NodeLauncher]:
    """Start real nodes for one test; every one of them is stopped when the test ends."""
    launcher = NodeLauncher(ros_master, ros_log_dir)
    try:
        yield launcher
    finally:
        launcher.stop_all()


@pytest.fixture
def wait():
    return wait_for
