"""Which processes a run started are still alive: every process it starts inherits a mark in its
environment, which survives what process groups and sessions do not (roslaunch puts each node in a
session of its own; an orphan is re-parented to init)."""
from __future__ import annotations

import os
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from mailbot_sim.processes import process_entry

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
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            environ = (d / "environ").read_bytes()
            command = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace").strip()
        except OSError:   # gone meanwhile, or not ours to read
            continue
        entry = process_entry(int(d.name))
        if needle in environ.split(b"\0") and entry is not None and entry.running:
            found.append(Marked(int(d.name), command))
    return found
