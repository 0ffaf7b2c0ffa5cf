"""Every process a run starts is gone when it ends: a delivered mission, a timed-out one, and a demo
interrupted mid-mission as a terminal does (SIGINT to its process group) or by SIGTERM.

The run is `scripts/demo.py` with the shortest mission of maps/analogue.yaml (one edge, no bag). Every
process it starts carries a mark in its environment (mailbot_testing.leftovers), so the check finds
them whatever sessions roslaunch gave them and whoever became their parent.
"""
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from mailbot_sim.processes import process_entry, stop_leftovers, wait_for
from mailbot_testing.leftovers import marked_env, marked_processes

REPO = Path(__file__).resolve().parents[1]
SHORT = ["--mission", "post1:post2", "--start", "post1", "--battery", "0.9", "--no-record"]
# What a run must have started, seen while it ran (so that "none left" is not vacuous).
EXPECTED = ("roslaunch", "rosmaster", "rosout", "mailbot_sim", "create_driver", "reasoner", "sensor_node")

pytestmark = pytest.mark.timeout(600)


class Demo:
    """scripts/demo.py in a process group of its own, its output read line by line."""

    def __init__(self, *args: str, tmp_path: Path) -> None:
        env, self.mark = marked_env()
        self.proc = subprocess.Popen([sys.executable, str(REPO / "scripts" / "demo.py"), *args,
                                      "--out", str(tmp_path / "run")], env=env, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True, start_new_session=True)
        self.lines = []
        self.seen = set()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.append(line)

    def said(self, text: str) -> bool:
        return any(text in line for line in self.lines)

    def note_processes(self) -> bool:
        """Adds what runs now to `seen`; True once every expected process has been seen."""
        for p in marked_processes(self.mark):
            self.seen.update(name for name in EXPECTED if name in p.command)
        return self.seen >= set(EXPECTED)

    def finish(self, timeout: float) -> int:
        self.proc.wait(timeout)   # a failure bound only
        self._reader.join(10)
        return self.proc.returncode

    @property
    def output(self) -> str:
        return "".join(self.lines)


@pytest.fixture
def demos():
    started = []

    def start(*args, tmp_path):
        d = Demo(*args, tmp_path=tmp_path)
        started.append(d)
        return d

    yield start
    for d in started:   # a failed test leaves nothing either
        if d.proc.poll() is None:
            d.proc.kill()
        stop_leftovers([e for e in (process_entry(p.pid) for p in marked_processes(d.mark)) if e])


@pytest.mark.parametrize("case,args,code,outcome", [
    ("delivered", [], 0, "result:        DELIVERED"),
    ("timed out", ["--timeout", "1"], 1, "result:        NOT DELIVERED"),
])
def test_a_short_mission_leaves_no_process_running(demos, tmp_path, case, args, code, outcome):
    demo = demos(*SHORT, *args, tmp_path=tmp_path)
    assert wait_for(lambda: demo.note_processes() or demo.proc.poll() is not None, 120, period=0.2), \
        (demo.seen, demo.output)
    assert demo.finish(400) == code, demo.output
    assert outcome in demo.output
    assert marked_processes(demo.mark) == []


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupted_demo_stops_every_process_it_started(demos, tmp_path, sig):
    demo = demos(*SHORT, tmp_path=tmp_path)
    assert wait_for(lambda: demo.said("mission sent") or demo.proc.poll() is not None, 120, period=0.1), \
        demo.output
    assert demo.note_processes(), (demo.seen, demo.output)
    os.killpg(demo.proc.pid, sig)   # as a terminal's Ctrl-C does: the demo's group, not its children's
    assert demo.finish(60) == 130, demo.output
    assert "demo: interrupted" in demo.output and "Traceback" not in demo.output
    assert not demo.said("result:"), demo.output
    assert marked_processes(demo.mark) == []


def test_what_a_killed_roslaunch_left_is_stopped_by_the_runner(demos, tmp_path):
    # roslaunch gone at once (SIGKILL: it stops nothing) leaves its master and nodes orphaned.
    demo = demos(*SHORT, tmp_path=tmp_path)
    assert wait_for(lambda: demo.said("mission sent") or demo.proc.poll() is not None, 120, period=0.1), \
        demo.output
    launch = [p for p in marked_processes(demo.mark) if "roslaunch" in p.command and "sim.launch" in p.command]
    assert len(launch) == 1, marked_processes(demo.mark)
    os.kill(launch[0].pid, signal.SIGKILL)
    assert demo.finish(120) == 1, demo.output
    assert "roslaunch exited with -9" in demo.output
    assert marked_processes(demo.mark) == []
