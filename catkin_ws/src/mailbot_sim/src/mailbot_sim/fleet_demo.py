"""The fleet demo (`make demo FLEET=3`, `scripts/demo.py --robots 3 --requests 10`): N robots on the
simulator (launch/fleet_sim.launch: the ROS graph, the dispatcher node included) serving random
requests sent through the dispatcher's `request` service, followed on its `request_states` topic and
on each robot's outbox.

`Tally` (no ROS) decides what the run shows and whether it passed: a request counts as delivered
exactly once when it ended `delivered` and its robots said `mailUpdate(delivered, RECEIVER)` for it
once. `run_fleet_demo` only wires processes and topics, as mission.run does for one robot; with a
chaos seed it also kills the dispatcher and a busy robot's reasoner (fleet_chaos) on the way.
"""
from __future__ import annotations

import os
import random
import signal
import subprocess
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from mailbot_agent.progress import describe_message
from mailbot_common.share import share_dir

from .fleet_chaos import BUSY, ChaosPlan, chaos_plan
from .mission import missing_subscriptions, unpause
from .processes import (ProcessEntry, descendants, free_port, ignore_stop_signals, master_is_up, set_handlers,
                        stop_leftovers, stop_process, terminate_as_interrupt, wait_for)

FINISHED = ("delivered", "failed", "cancelled")


def fleet_launch() -> Path:
    return share_dir("mailbot_agent") / "launch" / "fleet_sim.launch"


def random_requests(posts: Sequence[str], count: int, seed: int) -> List[Tuple[str, str]]:
    """`count` (sender, receiver) pairs of distinct posts, drawn from the seed."""
    rng = random.Random(seed)
    names = sorted(posts)
    if len(names) < 2:
        raise ValueError("requests need at least two posts")
    return [tuple(rng.sample(names, 2)) for _ in range(count)]   # type: ignore[misc]


@dataclass
class Tracked:
    id: int
    sender: str
    receiver: str
    asked_at: float                                   # sim s
    state: str = "queued"
    robot: str = ""
    states: List[Tuple[float, str, str]] = field(default_factory=list)   # (sim s, state, reason)
    deliveries: int = 0

    def at(self, state: str) -> Optional[float]:
        return next((t for t, s, _ in self.states if s == state), None)

    @property
    def once(self) -> bool:
        return self.state == "delivered" and self.deliveries == 1 and \
            sum(1 for _, s, _ in self.states if s == "delivered") == 1

    def summary(self) -> str:
        picked, done = self.at("carrying"), self.at("delivered")
        parts = [f"#{self.id} {self.sender} -> {self.receiver}: {self.state}"]
        if self.robot:
            parts.append(f"by {self.robot}")
        if picked is not None:
            parts.append(f"picked up after {picked - self.asked_at:.0f} s")
        if done is not None:
            parts.append(f"delivered after {done - self.asked_at:.0f} s")
        if self.state == "delivered" and not self.once:
            parts.append(f"NOT exactly once ({self.deliveries} deliveries said by the robots)")
        if self.state in ("failed", "cancelled") and self.states:
            parts[-1] += f" ({self.states[-1][2]})"
        return ", ".join(parts)


class Tally:
    """What the demo saw: the requests' state changes and the robots' delivery reports."""

    def __init__(self) -> None:
        self.requests: Dict[int, Tracked] = {}
        self.stray_deliveries: List[str] = []
        self.collisions = 0
        self.chaos: Optional[ChaosPlan] = None   # the kills of the run, when it has any
        self.now = 0.0          # sim s, the newest /clock seen
        self.lock = threading.Lock()

    def asked(self, rid: int, sender: str, receiver: str, now: float) -> None:
        with self.lock:
            self.requests.setdefault(rid, Tracked(rid, sender, receiver, now))

    def state(self, rid: int, sender: str, receiver: str, state: str, robot: str, reason: str, now: float
              ) -> Optional[str]:
        """A state change from request_states (it may come before the service's answer); the progress
        line to show, None for a repeat."""
        with self.lock:
            r = self.requests.setdefault(rid, Tracked(rid, sender, receiver, now))
            if r.states and r.states[-1][1:] == (state, reason):
                return None
            r.state, r.robot = state, robot or r.robot
            r.states.append((now, state, reason))
            return f"#{rid} {r.sender} -> {r.receiver}: {state}: {reason}"

    def outbox(self, robot: str, text: str, holding: Callable[[str, str], Optional[int]]) -> None:
        """A robot's outbox message; `holding(robot, receiver)` names the request it delivers."""
        try:
            p = describe_message(text)
        except ValueError:
            return
        if p.goal != "mailUpdate" or p.what != "delivered" or not p.args:
            return
        with self.lock:
            rid = holding(robot, p.args[0])
            if rid is None or rid not in self.requests:
                self.stray_deliveries.append(f"{robot} delivered to {p.args[0]}")
            else:
                self.requests[rid].deliveries += 1

    def holder(self, robot: str, receiver: str) -> Optional[int]:
        """The request `robot` is delivering to `receiver`: the oldest of its requests there that no
        delivery was said for yet (its state may already read delivered: the topics are not ordered)."""
        found = sorted(r.id for r in self.requests.values()
                       if r.robot == robot and r.receiver == receiver and r.deliveries == 0
                       and r.state in ("assigned", "collecting", "carrying", "delivered"))
        return found[0] if found else None

    @property
    def finished(self) -> bool:
        with self.lock:
            return bool(self.requests) and all(r.state in FINISHED for r in self.requests.values())

    def changes(self) -> int:
        """Request state changes seen so far (what the chaos plan counts)."""
        with self.lock:
            return sum(len(r.states) for r in self.requests.values())

    def holding(self) -> Dict[str, str]:
        """robot -> the state of the request it collects or carries."""
        with self.lock:
            return {r.robot: r.state for r in self.requests.values() if r.robot and r.state in BUSY}

    def delivered_once(self) -> int:
        return sum(1 for r in self.requests.values() if r.once)

    def passed(self, asked: int) -> bool:
        return len(self.requests) == asked and self.delivered_once() == asked and not self.stray_deliveries \
            and (self.chaos is None or self.chaos.done)

    def lines(self, asked: int) -> List[str]:
        out = [r.summary() for r in sorted(self.requests.values(), key=lambda r: r.id)]
        out += [f"stray delivery: {s}" for s in self.stray_deliveries]
        out += self.chaos.lines() if self.chaos else []
        out.append(f"robot-to-robot collisions: {self.collisions}")
        out.append(f"requests delivered: {self.delivered_once()}/{asked}")
        return out


@dataclass(frozen=True)
class FleetDemoSpec:
    robots: int = 3
    requests: int = 10
    map: Optional[Path] = None             # default: the launch file's (tunnels)
    seed: int = 0
    rate_factor: float = 2.0
    gap_s: float = 20.0                    # sim s between two requests
    wall_timeout: float = 1800.0
    out: Optional[Path] = None             # the run's directory (store, launch log)
    traffic: bool = True
    chaos_seed: Optional[int] = None       # kill -9 the dispatcher and a reasoner at points drawn from it


def run_fleet_demo(spec: FleetDemoSpec, posts: Sequence[str], emit: Callable[[str], None] = print) -> Tuple[bool, Tally]:
    """Start a master and fleet_sim.launch, send the requests, follow them to the end; (passed, tally)."""
    out = spec.out or Path(os.environ.get("ROS_HOME", Path.home() / ".ros")) / "fleet-demo" / time.strftime("%Y%m%d-%H%M%S")
    out.mkdir(parents=True, exist_ok=True)
    uri = f"http://localhost:{free_port()}/"
    env = dict(os.environ, ROS_MASTER_URI=uri, ROS_HOSTNAME=os.environ.get("ROS_HOSTNAME", "localhost"))
    os.environ["ROS_MASTER_URI"] = uri
    cmd = ["roslaunch", "-p", uri.rstrip("/").rsplit(":", 1)[-1], str(fleet_launch()), f"robots:={spec.robots}",
           f"rate_factor:={spec.rate_factor}", f"seed:={spec.seed}", f"db:={out / 'requests.db'}",
           "floor_texture:=false", f"traffic:={'true' if spec.traffic else 'false'}",
           f"link_dir:={out / 'ptys'}", "paused:=true"] + ([f"map:={spec.map}"] if spec.map else [])
    pairs = random_requests(posts, spec.requests, spec.seed)
    tally = Tally()
    if spec.chaos_seed is not None:
        tally.chaos = chaos_plan(spec.chaos_seed, spec.requests)
    launch: Optional[subprocess.Popen] = None
    graph: List[ProcessEntry] = []
    log = out / "fleet_sim.log"
    previous = terminate_as_interrupt()
    rospy = None
    try:
        with open(log, "wb") as f:
            launch = subprocess.Popen(cmd, env=env, stdout=f, stderr=subprocess.STDOUT, start_new_session=True)
        wait_for(lambda: master_is_up(uri) or launch.poll() is not None, 30.0)
        if launch.poll() is not None:
            raise RuntimeError(f"roslaunch exited with {launch.returncode} before the master was up; see {log}")
        import rospy as _rospy
        rospy = _rospy
        rospy.init_node("fleet_demo", anonymous=True, disable_signals=True)
        _follow(spec, tally, emit)
        emit(f"fleet demo: {spec.robots} robots, {spec.requests} requests; output in {out}")
        # the sim stands paused until every robot's graph listens, as the single-robot demo's (mission.py):
        # on a loaded machine the batteries would otherwise drain while the nodes import
        if not wait_for(lambda: _up(uri, spec.robots) or launch.poll() is not None, 120.0):
            missing = ", ".join(missing_subscriptions(uri, _namespaces(spec.robots))) or "the dispatcher or a reasoner"
            raise RuntimeError(f"the fleet did not come up within 120 s (still missing: {missing}); see {log}")
        unpause()
        if not wait_for(lambda: tally.now > 0.0 or launch.poll() is not None, 30.0):
            raise RuntimeError(f"the simulator's clock did not run once unpaused; see {log}")
        emit(f"[t={tally.now:7.1f}s] fleet up: the dispatcher and {spec.robots} robots' nodes listening; "
             f"the simulator's clock runs")
        graph = descendants(launch.pid)
        chaos = _start_chaos(tally, emit, launch)
        _send(spec, pairs, tally, emit, launch)
        wait_for(lambda: (tally.finished and (tally.chaos is None or tally.chaos.done)) or launch.poll() is not None,
                 spec.wall_timeout)
        chaos.set()
        if launch.poll() is not None:
            emit(f"fleet demo: roslaunch exited with {launch.returncode}; see {log}")
        elif not tally.finished:
            emit(f"fleet demo: wall timeout ({spec.wall_timeout:.0f} s) with requests still open")
    finally:
        ignore_stop_signals()
        if rospy is not None:
            rospy.signal_shutdown("fleet demo over")
        if launch is not None:
            stop_process(launch, grace=10.0)
        stop_leftovers(graph)
        set_handlers(previous)
    return tally.passed(spec.requests), tally


def _follow(spec: FleetDemoSpec, tally: Tally, emit: Callable[[str], None]) -> None:
    import rospy
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import String
    from mailbot_service.msg import RequestStates

    def clock(msg) -> None:
        tally.now = msg.clock.to_sec()

    def states(msg) -> None:
        for r in msg.requests:
            line = tally.state(r.id, r.sender, r.receiver, r.state, r.robot, r.reason, tally.now)
            if line:
                emit(f"[t={tally.now:7.1f}s] {line}")

    def collision(msg) -> None:
        tally.collisions += 1
        emit(f"[t={tally.now:7.1f}s] COLLISION {msg.data}")

    rospy.Subscriber("/clock", Clock, clock, queue_size=1)
    rospy.Subscriber("/dispatcher/request_states", RequestStates, states, queue_size=100)
    rospy.Subscriber("/sim/collisions", String, collision, queue_size=20)
    for k in range(spec.robots):
        name = f"mailbot{k + 1}"
        rospy.Subscriber(f"/{name}/outbox", String, lambda m, n=name: tally.outbox(n, m.data, tally.holder),
                         queue_size=100)


def _namespaces(robots: int) -> List[str]:
    return [f"/mailbot{k + 1}" for k in range(robots)]


def _up(uri: str, robots: int) -> bool:
    """The dispatcher serves requests and each robot's nodes have made their subscriptions."""
    import rospy
    try:
        rospy.wait_for_service("/dispatcher/request", timeout=0.5)
    except rospy.ROSException:
        return False
    return not missing_subscriptions(uri, _namespaces(robots))


def _node_pid(node: str) -> int:
    """The pid of a ROS node as its own XML-RPC server says; 0 while it is down (or not yet up)."""
    import xmlrpc.client
    import rosgraph
    try:
        uri = rosgraph.Master("/fleet_demo").lookupNode(node)
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/fleet_demo")
        return int(pid) if code == 1 else 0
    except (rosgraph.MasterError, OSError, xmlrpc.client.Error):
        return 0


def _start_chaos(tally: Tally, emit, launch) -> threading.Event:
    """A thread making the chaos plan's kills as their points come and noting each respawn."""
    stop = threading.Event()
    plan = tally.chaos
    if plan is None:
        return stop

    def loop() -> None:
        while not stop.wait(0.1) and launch.poll() is None:
            kill = plan.due(tally.changes(), tally.holding())
            pid = _node_pid(kill.node) if kill else 0
            if kill and pid:
                os.kill(pid, signal.SIGKILL)
                kill.pid = pid
                emit(f"[t={tally.now:7.1f}s] kill -9 {kill.node} (pid {pid}) after {tally.changes()} state changes")
            for k in plan.kills:
                back = _node_pid(k.node) if k.pid and not k.new_pid else 0
                if back and back != k.pid:
                    k.new_pid = back
                    emit(f"[t={tally.now:7.1f}s] {k.node} respawned (pid {back})")

    threading.Thread(target=loop, name="fleet-chaos", daemon=True).start()
    return stop


def _ask(ask, lister, sender: str, receiver: str, requester: str, launch):
    """The request service's reply; a call the dispatcher died in is retried once it is back, unless
    the request was stored before it died (found by its requester, unique per request)."""
    import rospy
    while True:
        try:
            return ask(sender=sender, receiver=receiver, requester=requester, urgent=False)
        except (rospy.ServiceException, rospy.ROSException, OSError):
            if launch.poll() is not None:
                raise RuntimeError("roslaunch exited while a request was being sent")
            rospy.wait_for_service("/dispatcher/request", timeout=120.0)
            try:
                stored = [r for r in lister(states=[]).requests if r.requester == requester]
            except (rospy.ServiceException, OSError):
                continue
            if stored:
                return type("Reply", (), {"ok": True, "error": "", "request": stored[0]})()


def _send(spec: FleetDemoSpec, pairs, tally: Tally, emit, launch) -> None:
    import rospy
    from mailbot_service.srv import List as ListSrv
    from mailbot_service.srv import Request as RequestSrv
    ask = rospy.ServiceProxy("/dispatcher/request", RequestSrv)
    lister = rospy.ServiceProxy("/dispatcher/list", ListSrv)
    for i, (sender, receiver) in enumerate(pairs):
        if i:
            due = tally.now + spec.gap_s
            wait_for(lambda: tally.now >= due or launch.poll() is not None, spec.wall_timeout)
        if launch.poll() is not None:
            return
        reply = _ask(ask, lister, sender, receiver, f"demo-{i + 1}", launch)
        if not reply.ok:
            emit(f"[t={tally.now:7.1f}s] request {sender} -> {receiver} refused: {reply.error}")
            continue
        tally.asked(reply.request.id, sender, receiver, tally.now)
        q = reply.request
        line = tally.state(q.id, sender, receiver, q.state, q.robot, q.reason, tally.now)
        emit(f"[t={tally.now:7.1f}s] request {reply.request.id}: {sender} -> {receiver}"
             + (f"; {line.split(': ', 1)[1]}" if line else ""))


__all__ = ["FleetDemoSpec", "Tally", "Tracked", "random_requests", "run_fleet_demo", "fleet_launch"]
