"""Faults done to the ROS graph of a running mission, at chosen points of its route.

A `FaultPlan` watches the session's master while `mailbot_sim.mission.run` drives a mission: each
step waits for the robot's first post point at a given post, then for a number of simulated seconds
(the robot is then mid-edge), and does its fault: a request on the sim's `sim/fault` topic (cable
pulled, camera gone), a node killed with SIGKILL (roslaunch respawns it), a node stopped with SIGSTOP
and continued later. It records what it did and every /rosout line, so a test can assert on the story.
"""
from __future__ import annotations

import os
import signal
import threading
import time
import xmlrpc.client
from dataclasses import dataclass, field
from typing import Callable, List, Optional, Tuple

CALLER = "/pytest_fault_plan"


class PlanAborted(Exception):
    """The mission ended (or the plan was stopped) before a step could happen."""


@dataclass
class Step:
    post: str                        # the post whose first post point starts the countdown...
    delay_s: float                   # ...of this many simulated seconds
    action: Callable[["FaultPlan"], None]
    name: str
    after_log: Optional[Tuple[str, str]] = None  # (node, text): the countdown starts at this /rosout line instead
    fired_at: Optional[float] = None            # sim time the fault began
    last_post_at_fire: Optional[str] = None      # the robot's post point then (mid-edge: the one it left)
    done_at: Optional[float] = None              # sim time the step's action returned
    log_at_fire: int = 0                          # how many /rosout lines had come when the fault began
    notes: List[str] = field(default_factory=list)


class FaultPlan:
    def __init__(self, rospy, master_uri: str) -> None:
        from rosgraph_msgs.msg import Clock, Log
        from std_msgs.msg import String
        self.rospy = rospy
        self.master = xmlrpc.client.ServerProxy(master_uri)
        self.steps: List[Step] = []
        self.cond = threading.Condition()
        self.now = 0.0
        self.post_points: List[Tuple[float, str]] = []      # (sim time, current post), each change
        self.post_point_texts: List[Tuple[float, str]] = []  # (sim time, the message), every one
        self.directions: List[Tuple[float, str]] = []        # (sim time, the navigator's direction(D,X))
        self.log: List[Tuple[str, str]] = []                 # (node, message) from /rosout
        self.error: Optional[BaseException] = None
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self._fault_pub = rospy.Publisher("/sim/fault", String, queue_size=10)
        self._String = String
        self._subs = [rospy.Subscriber("/clock", Clock, self._on_clock, queue_size=10),
                      rospy.Subscriber("/postPoint", String, self._on_post_point, queue_size=100),
                      rospy.Subscriber("/perceptions", String, self._on_perceptions, queue_size=1000),
                      rospy.Subscriber("/rosout", Log, self._on_log, queue_size=1000)]

    # -- what the plan hears -----------------------------------------------------------------------
    def _on_clock(self, msg) -> None:
        with self.cond:
            self.now = msg.clock.to_sec()
            self.cond.notify_all()

    def _on_post_point(self, msg) -> None:
        current = msg.data[len("postPoint("):].split(",", 1)[0]
        with self.cond:
            self.post_point_texts.append((self.now, msg.data))
            if not self.post_points or self.post_points[-1][1] != current:
                self.post_points.append((self.now, current))
            self.cond.notify_all()

    def _on_perceptions(self, msg) -> None:
        if msg.data.startswith("direction("):
            with self.cond:
                self.directions.append((self.now, msg.data))

    def _on_log(self, msg) -> None:
        with self.cond:
            self.log.append((msg.name, msg.msg))

    def logged(self, node: str, text: str) -> List[str]:
        """The /rosout lines of `node` (e.g. /create_driver) that contain `text`."""
        with self.cond:
            return [m for n, m in self.log if n == node and text in m]

    def posts_visited(self) -> List[str]:
        with self.cond:
            return [p for _, p in self.post_points]

    # -- the steps ---------------------------------------------------------------------------------
    def at(self, post: str, delay_s: float, action: Callable[["FaultPlan"], None], name: str,
           after_log: Optional[Tuple[str, str]] = None) -> Step:
        """After the first post point at `post` (and then the first `after_log` line), `delay_s` sim s."""
        step = Step(post, delay_s, action, name, after_log)
        self.steps.append(step)
        return step

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name="fault_plan", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        with self.cond:
            self.cond.notify_all()
        if self._thread is not None:
            self._thread.join(30.0)
        for s in self._subs:
            s.unregister()
        self._fault_pub.unregister()

    def _run(self) -> None:
        seen = 0   # post points consumed by earlier steps
        try:
            for step in self.steps:
                seen = self._wait(lambda: self._first_at(step.post, seen))
                start = self.post_points[seen - 1][0]
                if step.after_log is not None:
                    since = len(self.log)
                    self._wait(lambda: any(n == step.after_log[0] and step.after_log[1] in m
                                           for n, m in self.log[since:]))
                    start = self.now
                self._wait(lambda: self.now >= start + step.delay_s)
                step.fired_at = self.now
                step.last_post_at_fire = self.post_points[-1][1]
                step.log_at_fire = len(self.log)
                step.action(self)
                step.done_at = self.now
                seen = len(self.post_points)
        except PlanAborted:
            pass
        except BaseException as exc:  # noqa: BLE001 - reported by the test, not lost in a thread
            self.error = exc

    def _first_at(self, post: str, since: int) -> int:
        """1 + the index of the first post point at `post` from `since` on; 0 while there is none."""
        for i in range(since, len(self.post_points)):
            if self.post_points[i][1] == post:
                return i + 1
        return 0

    def _wait(self, predicate, wall_timeout: float = 600.0):
        deadline = time.monotonic() + wall_timeout
        with self.cond:
            while not self._stop.is_set():
                got = predicate()
                if got:
                    return got
                if time.monotonic() > deadline:
                    raise TimeoutError("fault plan: waited over 600 s wall")
                self.cond.wait(0.2)
        raise PlanAborted()

    def wait_sim(self, seconds: float) -> None:
        until = self.now + seconds
        self._wait(lambda: self.now >= until)

    # -- the faults --------------------------------------------------------------------------------
    def sim_fault(self, kind: str, lasts: float) -> None:
        self._fault_pub.publish(self._String(f"{{kind: {kind}, lasts: {lasts}}}"))

    def pid_of(self, node: str) -> Optional[int]:
        code, _, uri = self.master.lookupNode(CALLER, node)
        if code != 1:
            return None
        try:
            code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(CALLER)
        except OSError:
            return None    # registered still, but its process is gone
        return pid if code == 1 else None

    def connected_topics(self, node: str) -> set:
        """The topics on which the node has a live connection (its XML-RPC getBusInfo)."""
        try:
            code, _, uri = self.master.lookupNode(CALLER, node)
            code2, _, info = xmlrpc.client.ServerProxy(uri).getBusInfo(CALLER) if code == 1 else (0, "", [])
        except (OSError, xmlrpc.client.Error):
            return set()
        # each entry: [id, destination, direction, transport, topic, connected, ...]
        return {c[4] for c in info if len(c) > 5 and c[5]} if code2 == 1 else set()

    def kill_and_await_respawn(self, node: str, step: Step, topics: Tuple[str, ...] = ()) -> None:
        """SIGKILL the node; return once a new process has registered under its name and has a
        connection on each of `topics` (it has rejoined the graph, not only started)."""
        old = self.pid_of(node)
        assert old is not None, f"{node} is not running"
        os.kill(old, signal.SIGKILL)
        step.notes.append(f"killed {node} pid {old}")
        deadline = time.monotonic() + 120.0
        while not self._stop.is_set() and time.monotonic() < deadline:
            new = self._pid_quietly(node)
            if new not in (None, old) and set(topics) <= self.connected_topics(node):
                step.notes.append(f"respawned {node} pid {new}")
                return
            time.sleep(0.2)
        raise PlanAborted() if self._stop.is_set() else TimeoutError(f"{node} was not respawned within 120 s")

    def _pid_quietly(self, node: str) -> Optional[int]:
        try:
            return self.pid_of(node)
        except (OSError, xmlrpc.client.Error):
            return None

    def pause(self, node: str, sim_s: float, step: Step) -> None:
        """SIGSTOP the node for `sim_s` simulated seconds, then SIGCONT."""
        pid = self.pid_of(node)
        assert pid is not None, f"{node} is not running"
        os.kill(pid, signal.SIGSTOP)
        step.notes.append(f"stopped {node} pid {pid}")
        try:
            self.wait_sim(sim_s)
        finally:
            os.kill(pid, signal.SIGCONT)
        step.notes.append(f"continued {node} pid {pid}")
