"""Process primitives for the mission runner (`make demo`), `make bags` and the test support: free ports,
polling, a master's liveness, clean shutdown of process trees, and stop signals as Ctrl-C.

Never port 11311, never a fixed port, every process in its own session so that a SIGINT to its
group stops it and its children the way Ctrl-C does, and harder signals only when it lingers.
"""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import threading
import xmlrpc.client
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Sequence

from mailbot_common.polling import wait_for  # noqa: F401 (the runners' and tests' one, named from here)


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


@dataclass(frozen=True)
class ProcessEntry:
    """One line of the process table, as /proc/PID/stat has it."""
    pid: int
    ppid: int
    pgid: int
    sid: int
    state: str
    start: int        # clock ticks since boot: with the pid, names one process even after pid reuse

    @property
    def running(self) -> bool:
        return self.state not in ("Z", "X")   # a zombie has exited, only its parent has not reaped it


def process_entry(pid: int) -> Optional[ProcessEntry]:
    """The process `pid` now, None when there is none."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError, PermissionError):
        return None
    # the command name (field 2) may hold spaces and parentheses: the fields after it start at the last ')'
    fields = stat[stat.rindex(")") + 2:].split()
    return ProcessEntry(pid=pid, ppid=int(fields[1]), pgid=int(fields[2]), sid=int(fields[3]),
                        state=fields[0], start=int(fields[19]))


def process_table() -> List[ProcessEntry]:
    entries = (process_entry(int(d.name)) for d in Path("/proc").iterdir() if d.name.isdigit())
    return [e for e in entries if e is not None]


def descendants(pid: int) -> List[ProcessEntry]:
    """Every process below `pid` now, children first (roslaunch's nodes and master, rosbag's recorder)."""
    children: Dict[int, List[ProcessEntry]] = {}
    for e in process_table():
        children.setdefault(e.ppid, []).append(e)
    out: List[ProcessEntry] = []
    todo = [pid]
    while todo:
        for child in children.get(todo.pop(0), []):
            out.append(child)
            todo.append(child.pid)
    return out


def still_running(entries: Iterable[ProcessEntry]) -> List[ProcessEntry]:
    """Those of `entries` that still run (the same process: same pid and start time)."""
    alive = []
    for e in entries:
        now = process_entry(e.pid)
        if now is not None and now.start == e.start and now.running:
            alive.append(now)
    return alive


def stop_process(proc: subprocess.Popen, grace: float = 5.0) -> None:
    """SIGINT the process group as Ctrl-C does, then SIGTERM, SIGKILL; then whatever it started and left.

    roslaunch puts each node and its master in a session of their own, so signalling its group does
    not reach them: roslaunch stops them itself, but if it dies first (or is killed, its own escalation
    being slower than ours) they are orphaned. So the tree is noted before the first signal and what
    is left of it is stopped afterwards.
    """
    tree = descendants(proc.pid)
    for sig, wait in ((signal.SIGINT, grace), (signal.SIGTERM, 2.0), (signal.SIGKILL, 2.0)):
        if proc.poll() is not None:
            break
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        try:
            proc.wait(wait)
        except subprocess.TimeoutExpired:
            continue
    stop_leftovers(tree)


def stop_leftovers(entries: Sequence[ProcessEntry], grace: float = 3.0) -> None:
    """SIGINT what still runs of `entries` (a node's second SIGINT is its hard stop), then SIGKILL."""
    for sig, wait in ((signal.SIGINT, grace), (signal.SIGKILL, 2.0)):
        alive = still_running(entries)
        if not alive:
            return
        for e in alive:
            try:
                os.kill(e.pid, sig)
            except ProcessLookupError:
                pass
        wait_for(lambda: not still_running(alive), wait, period=0.05)


# What stops a run: Ctrl-C, `kill`/`timeout`/a CI runner, a closed terminal.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
Handlers = Dict[int, object]


def terminate_as_interrupt() -> Handlers:
    """SIGTERM and SIGHUP raise KeyboardInterrupt as Ctrl-C does, so that a run stops through its
    clean-up instead of ending at once and orphaning what it started; returns the old handlers.

    Ctrl-C itself does too when the run was started with SIGINT ignored (a background job of a
    non-interactive shell, `cmd &` in a script, nohup's way): an ignored signal stays ignored in
    every process started from it, so neither the run nor roslaunch's nodes nor a test's demo would
    stop on SIGINT (a test run started so failed three tests that interrupt what they start)."""
    previous = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    handlers = {signal.SIGTERM: _raise_interrupt, signal.SIGHUP: _raise_interrupt}
    if previous[signal.SIGINT] == signal.SIG_IGN:
        handlers[signal.SIGINT] = signal.default_int_handler
    set_handlers(handlers)
    return previous


def ignore_stop_signals() -> Handlers:
    """For a clean-up that a second Ctrl-C must not cut short (that is what would orphan a launch)."""
    previous = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    set_handlers(dict.fromkeys(STOP_SIGNALS, signal.SIG_IGN))
    return previous


def set_handlers(handlers: Handlers) -> None:
    if threading.current_thread() is threading.main_thread():   # Python's rule for signal handlers
        for s, handler in handlers.items():
            signal.signal(s, signal.SIG_DFL if handler is None else handler)


def _raise_interrupt(signum: int, _frame) -> None:
    raise KeyboardInterrupt(signal.Signals(signum).name)
