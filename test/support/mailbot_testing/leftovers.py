"""Which processes a run started are still alive: every process it starts inherits a mark in its
environment, which survives what process groups and sessions do not (roslaunch puts each node in a
session of its own; an orphan is re-parented to init)."""
from __future__ import annotations

import os
import signal
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from mailbot_sim.processes import process_table

MARK = "MAILBOT_TEST_RUN"


@dataclass(frozen=True)
class Marked:
    pid: int
    command: str


def marked_env(env: Optional[Dict[str, str]] = None) -> Tuple[Dict[str, str], str]:
    """A copy of `env` (default os.environ) with a new mark, and the mark."""
    mark = uuid.uuid4().hex
    return dict(os.environ if env is None else env, **{MARK: mark}), mark


def marked_processes(mark: str) -> List[Marked]:
    """The running processes (zombies are not) whose environment carries `mark`."""
    needle = f"{MARK}={mark}".encode()
    found = []
    for entry in process_table():
        if not entry.running:
            continue
        try:
            environ = Path(f"/proc/{entry.pid}/environ").read_bytes()
            command = Path(f"/proc/{entry.pid}/cmdline").read_bytes().replace(b"\0", b" ")
        except OSError:   # gone meanwhile, or not ours to read
            continue
        if needle in environ.split(b"\0"):
            found.append(Marked(entry.pid, command.decode(errors="replace").strip()))
    return found


def kill_marked(mark: str) -> None:
    """SIGKILL what still runs with `mark` (a clean-up: what a test's stop left behind)."""
    for p in marked_processes(mark):
        try:
            os.kill(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
