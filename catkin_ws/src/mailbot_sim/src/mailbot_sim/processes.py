"""Process primitives for the mission runner (`make demo`) and the test support: free ports, polling,
a master's liveness, and clean shutdown of process groups.

Never port 11311, never a fixed port, every process in its own session so that a SIGINT to its
group stops it and its children the way Ctrl-C does, and harder signals only when it lingers.
"""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import time
import xmlrpc.client
from typing import Callable, List, Optional

def wait_for(predicate: Callable[[], bool], timeout: float = 10.0, period: float = 0.02) -> bool:
    """Poll until predicate() is true; False on timeout (the caller says what it waited for)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(period)
    return predicate()


def master_is_up(uri: str) -> bool:
    """Whether a ROS master answers at `uri`."""
    try:
        return xmlrpc.client.ServerProxy(uri).getPid("/mailbot")[0] == 1
    except OSError:
        return False


def free_port() -> int:
    """A TCP port nobody listens on now (never 11311)."""
    while True:
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        if port != 11311:
            return port


def stop_process(proc: subprocess.Popen, grace: float = 5.0) -> None:
    """SIGINT the process group, as roslaunch does, then SIGKILL what is left."""
    if proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGINT, grace), (signal.SIGTERM, 2.0), (signal.SIGKILL, 2.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(wait)
            return
        except subprocess.TimeoutExpired:
            continue
