"""Runs mail missions end to end on the simulator: sim.launch, the user's messages, progress, a bag, a summary.

This is what `make demo` and the end-to-end tests share. It starts `launch/sim.launch` against a
master (its own on a free port, or the caller's), records a rosbag of the agent's and the sensors'
topics, sends each mission as the user interface does (tell dockStation, then achieve
collectAndDeliverMail, as sender `user`), prints progress lines stamped with simulated time, and
returns a `MissionResult` with the measured summary (`mailbot_report.mission_log`).

Everything that decides what a line says or what counts lives in the pure modules it uses
(`mailbot_agent.progress`, `mailbot_report.mission_log`); this module only wires processes and topics.
"""
from __future__ import annotations

import math
import os
import subprocess
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from mailbot_common.share import share_dir
from mailbot_perception.maps import default_map_path
from mailbot_report.mission_log import MissionLog, MissionSummary
from mailbot_agent.progress import MILESTONE, STEP, MissionWatch, describe_message, mission_messages, shown

from .processes import (ProcessEntry, descendants, free_port, ignore_stop_signals, master_is_up, set_handlers,
                        stop_leftovers, stop_process, terminate_as_interrupt, wait_for)


# launch/ and asl/ are mailbot_agent's share: the repository's folders from the source tree, the copies in an install
def sim_launch() -> Path:
    return share_dir("mailbot_agent") / "launch" / "sim.launch"


def default_program() -> Path:
    return share_dir("mailbot_agent") / "asl" / "mailbot.asl"


# What a run records: the agent's topics (the paper's section 6.4 logs) and the sensor-level ones.
RECORDED_TOPICS = ("/perceptions", "/actions", "/action_requests", "/action_status", "/inbox", "/outbox",
                   "/reasoningPerformance", "/reasoner/mind",
                   "/battery/charge_ratio", "/line_sensor/raw", "/camera/image_raw", "/postPoint",
                   "/setDestination", "/cmd_vel", "/odom", "/tf", "/tf_static", "/clock")

# The graph is up when each node has made a subscription it makes in every mode (topic, node), once
# its core is built: until then the simulator stands paused, as lockstep's clock does not run while
# its cores are built. Its sim time would otherwise drain the battery while, on a loaded machine,
# the nodes import for seconds: Figure 6's battery then went low before the mail was collected.
GRAPH_SUBSCRIPTIONS = (("/inbox", "/reasoner"), ("/perceptions", "/reasoner"),
                       ("/perceptions", "/action_translator"), ("/camera/image_raw", "/sensor_node"),
                       ("/line_sensor/raw", "/sensor_node"), ("/postPoint", "/navigator"),
                       ("/battery/charge_ratio", "/battery_translator"), ("/cmd_vel", "/create_driver"))


@dataclass(frozen=True)
class MissionSpec:
    """One run: where the robot starts, what it is asked, and how the simulated world behaves."""
    missions: Tuple[Tuple[str, str], ...] = (("post1", "post4"),)   # (sender, receiver), in order
    dock: str = "post5"
    map: Path = field(default_factory=default_map_path)
    asl: Path = field(default_factory=default_program)
    start: str = "post1"
    battery: float = 0.9
    rate_factor: float = 3.0
    drain_factor: float = 1.0
    charge_factor: float = 1.0
    line_flicker: float = 0.0
    qr_miss: float = 0.0
    seed: int = 0
    hazards: str = "[]"             # YAML list of obstacles, cliff edges, lifts (mailbot_sim.hazards)
    sim_timeout: float = 600.0      # simulated seconds for the whole run
    wall_timeout: float = 400.0     # wall seconds, whatever the sim does
    gap_s: float = 2.0              # simulated seconds between one mission's end and the next request
    request_at: float = 1.0         # sim s when the first mission is sent, as lockstep's (sensors have spoken)
    record_dir: Optional[Path] = None
    rviz: bool = False
    verbosity: str = STEP           # which progress lines are printed (milestone, step, detail)
    action_feedback: bool = False   # actions wait for the translator's answer (with asl/mailbot_feedback.asl)

    def launch_args(self) -> List[str]:
        args = {"map": self.map, "asl": self.asl, "start": self.start, "battery": self.battery,
                "rate_factor": self.rate_factor, "drain_factor": self.drain_factor,
                "charge_factor": self.charge_factor, "line_flicker": self.line_flicker,
                "qr_miss": self.qr_miss, "seed": self.seed, "hazards": self.hazards,
                "rviz": str(self.rviz).lower(), "action_feedback": str(self.action_feedback).lower(),
                "paused": "true"}
        return [f"{k}:={v}" for k, v in args.items()]


@dataclass
class MissionResult:
    delivered: bool                 # every mission of the spec completed
    completed: int                  # how many did
    reason: str                     # why the run ended
    sim_time: float
    wall_time: float
    summary: MissionSummary
    lines: List[str] = field(default_factory=list)
    bag: Optional[Path] = None
    launch_log: Optional[Path] = None


class _Listener:
    """The in-process rospy side: /clock, the agent's topics into a MissionLog, progress from the outbox."""

    def __init__(self, spec: MissionSpec, emit: Callable[[str], None]) -> None:
        import rospy
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        from std_msgs.msg import Float32, String

        self.spec, self.emit = spec, emit
        self.lock = threading.Lock()
        self.log = MissionLog()
        self.now = 0.0                      # latest simulated time from /clock
        self.clock_seen = False
        self.watch: Optional[MissionWatch] = None
        self.completed = 0
        self.charging = False
        self._last_pct: Optional[int] = None
        self._recent: List[str] = []        # the last lines printed: a turn asked for again is not news
        self.outbox_count = 0               # /outbox messages received: the recorder must have them too
        self._subs = [
            rospy.Subscriber("/clock", Clock, self._clock, queue_size=10),
            rospy.Subscriber("/outbox", String, self._outbox, queue_size=1000),
            rospy.Subscriber("/actions", String, lambda m: self._add("actions", m.data), queue_size=1000),
            rospy.Subscriber("/perceptions", String, lambda m: self._add("perceptions", m.data), queue_size=1000),
            rospy.Subscriber("/reasoningPerformance", String, lambda m: self._add("reasoningPerformance", m.data),
                             queue_size=1000),
            rospy.Subscriber("/battery/charge_ratio", Float32, self._battery, queue_size=100),
            rospy.Subscriber("/odom", Odometry, self._odom, queue_size=100),
        ]
        self.inbox = rospy.Publisher("/inbox", String, queue_size=10)
        self._String = String

    def close(self) -> None:
        for s in self._subs:
            s.unregister()
        self.inbox.unregister()

    def say(self, text: str) -> None:
        self.emit(f"[t={self.now:7.1f}s] {text}")

    def _clock(self, msg) -> None:
        self.now = msg.clock.to_sec()
        self.clock_seen = True

    def _add(self, topic: str, value) -> None:
        with self.lock:
            self.log.add(self.now, topic, value)

    def _outbox(self, msg) -> None:
        self.outbox_count += 1
        self._add("outbox", msg.data)
        try:
            progress = describe_message(msg.data)
        except ValueError:
            return  # counted as malformed by the MissionLog
        if progress.goal == "mailUpdate" and progress.what == "docked" and not self.charging:
            self.charging, self._last_pct = True, None
        elif progress.goal == "mailUpdate" and progress.what == "undocked":
            self.charging = False
        if shown(progress, self.spec.verbosity) and (progress.level == MILESTONE or progress.text not in self._recent):
            self._recent = (self._recent + [progress.text])[-3:]
            self.say(progress.text)
        if self.watch is not None and self.watch.feed(progress):
            self.watch = None
            self.completed += 1

    def _battery(self, msg) -> None:
        self._add("battery/charge_ratio", msg.data)
        if self.charging and math.isfinite(msg.data):
            pct = int(msg.data * 100) // 10 * 10
            if self._last_pct is None or pct > self._last_pct:
                self._last_pct = pct
                self.say(f"charging: {msg.data * 100:.0f} %")

    def _odom(self, msg) -> None:
        p = msg.pose.pose.position
        with self.lock:
            self.log.add_pose(self.now, p.x, p.y)

    def send_mission(self, sender: str, receiver: str, first_id: int) -> None:
        tell, achieve = mission_messages(sender, receiver, self.spec.dock, first_id)
        self.watch = MissionWatch(sender, receiver)
        for text in (tell, achieve):
            self.log.add(self.now, "inbox", text)
            self.inbox.publish(self._String(data=text))
        self.say(f"mission sent: collect at {sender}, deliver to {receiver}, dock at {self.spec.dock}")


def ensure_rospy(name: str = "mailbot_mission") -> None:
    import rospy
    if not rospy.core.is_initialized():
        rospy.init_node(name, anonymous=True, disable_signals=True)


def run(spec: MissionSpec, emit: Callable[[str], None] = print, master_uri: Optional[str] = None) -> MissionResult:
    """Run the spec's missions on the simulator; `master_uri` None starts a master of its own."""
    own_master = master_uri is None
    uri = master_uri or f"http://localhost:{free_port()}/"
    env = dict(os.environ, ROS_MASTER_URI=uri, ROS_HOSTNAME=os.environ.get("ROS_HOSTNAME", "localhost"))
    os.environ["ROS_MASTER_URI"] = uri
    log_dir = Path(env.get("ROS_HOME", Path.home() / ".ros")) / "missions"
    log_dir.mkdir(parents=True, exist_ok=True)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    launch_log = log_dir / f"sim-{stamp}-{os.getpid()}.log"
    # sim.launch sets params on the master that roslaunch leaves behind; a caller's master gets its
    # params back as they were, or every node started on it later waits for a /clock that nobody
    # publishes any more (/use_sim_time), and a navigator started later resumes this run's
    # destination (/navigator/resume).
    restore_params = None if own_master else _ParamSnapshot(uri)
    cmd = ["roslaunch"] + (["-p", uri.rstrip("/").rsplit(":", 1)[-1]] if own_master else []) \
        + [str(sim_launch())] + spec.launch_args()
    wall0 = time.monotonic()
    launch = recorder = bag = None
    graph: List[ProcessEntry] = []   # what roslaunch started, in case it dies before it can stop them
    listener: Optional[_Listener] = None
    lines: List[str] = []

    def say(text: str) -> None:
        lines.append(text)
        emit(text)

    reason = "not started"
    previous_handlers = terminate_as_interrupt()
    try:
        with open(launch_log, "wb") as out:
            launch = subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
        wait_for(lambda: master_is_up(uri) or launch.poll() is not None, 30.0)
        if launch.poll() is not None:
            raise RuntimeError(f"roslaunch exited with {launch.returncode} before the master was up; see {launch_log}")
        ensure_rospy()
        listener = _Listener(spec, say)
        if spec.record_dir is not None:
            spec.record_dir.mkdir(parents=True, exist_ok=True)
            bag = spec.record_dir / "mission.bag"
            recorder = subprocess.Popen(["rosbag", "record", "--lz4", "-O", str(bag), *RECORDED_TOPICS],
                                        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                        start_new_session=True)
        if not wait_for(lambda: listener.clock_seen and listener.inbox.get_num_connections() > 0
                     and not missing_subscriptions(uri) or launch.poll() is not None, 60.0):
            raise RuntimeError(f"the graph did not come up within 60 s (still missing: "
                               f"{', '.join(missing_subscriptions(uri)) or 'the clock'}); see {launch_log}")
        if launch.poll() is not None:
            raise RuntimeError(f"roslaunch exited with {launch.returncode} while starting; see {launch_log}")
        time.sleep(1.0)  # the recorder and the remaining subscribers connect
        unpause()
        graph = descendants(launch.pid)
        say(f"simulator up: map {spec.map.name}, robot at {spec.start}, battery {spec.battery:.0%}, "
            f"x{spec.rate_factor:g} real time")
        # the recorder's count and the listener's differ by what was said before both listened
        recorded0, heard0 = (_recorded_outbox(uri), listener.outbox_count) if recorder is not None else (0, 0)
        reason = _run_missions(spec, listener, launch, wall0)
        if recorder is not None and recorded0 >= 0:
            wait_for(lambda: _recorded_outbox(uri) - recorded0 >= listener.outbox_count - heard0
                     or recorder.poll() is not None, 15.0)
            time.sleep(0.3)   # its callback, which queues a received message for writing, runs just after
    finally:
        # A second Ctrl-C must not cut the clean-up short: that is what would orphan the launch.
        ignore_stop_signals()
        if recorder is not None:
            stop_process(recorder, grace=8.0)
        if listener is not None:
            listener.close()
        if own_master and listener is not None:
            import rospy
            rospy.signal_shutdown("mission over")  # before its master goes: no "cannot reach master" noise
        if launch is not None:
            stop_process(launch, grace=10.0)
        stop_leftovers(graph)
        if restore_params is not None:
            restore_params.restore()
        set_handlers(previous_handlers)
    wall = time.monotonic() - wall0
    with listener.lock:
        summary = listener.log.summary()
    return MissionResult(delivered=listener.completed == len(spec.missions), completed=listener.completed,
                         reason=reason, sim_time=listener.now, wall_time=wall, summary=summary, lines=lines,
                         bag=bag if bag is not None and bag.exists() else None, launch_log=launch_log)


class _ParamSnapshot:
    """A master's params, to put them back as they were: those added deleted, those changed restored."""

    CALLER = "/mailbot_mission"

    def __init__(self, uri: str) -> None:
        import xmlrpc.client
        self.master = xmlrpc.client.ServerProxy(uri)
        self.values = self._flat()

    def _flat(self) -> Dict[str, object]:
        out: Dict[str, object] = {}

        def walk(prefix: str, value: object) -> None:
            if isinstance(value, dict) and value:
                for k, v in value.items():
                    walk(f"{prefix.rstrip('/')}/{k}", v)
            else:
                out[prefix] = value
        walk("/", self.master.getParam(self.CALLER, "/")[2])
        return out

    def restore(self) -> None:
        for name, value in self._flat().items():
            if name not in self.values:
                self.master.deleteParam(self.CALLER, name)
            elif value != self.values[name]:
                self.master.setParam(self.CALLER, name, self.values[name])


def _recorded_outbox(uri: str) -> int:
    """How many /outbox messages `rosbag record` has received (-1: no recorder to ask).

    The last mission ends on a missionComplete that the listener has just read; the recorder reads
    the same message on its own connection and, on a loaded machine, later. Stopped before it has,
    the bag (and its report) lacks the mission's end. roscpp's getBusStats counts, per subscription
    link, the messages received."""
    import xmlrpc.client
    master = xmlrpc.client.ServerProxy(uri)
    me = "/mailbot_mission"
    try:
        _, _, (_, subscribed, _) = master.getSystemState(me)
        # rosbag record's node is anonymous (record_<stamp>); a run starts one
        names = [n for topic, nodes in subscribed if topic == "/outbox" for n in nodes if n.startswith("/record_")]
        total = 0
        for name in names:
            _, _, node_uri = master.lookupNode(me, name)
            stats = xmlrpc.client.ServerProxy(node_uri).getBusStats(me)
            # roscpp answers [publications, subscriptions] without the API's [code, message, value]
            subscriptions = (stats[2] if isinstance(stats[0], int) else stats)[1]
            total += sum(int(link[2]) for topic, links in subscriptions if topic == "/outbox" for link in links)
    except (OSError, xmlrpc.client.Error, ValueError, TypeError, IndexError):
        return -1
    return total if names else -1


def missing_subscriptions(uri: str, namespaces: Sequence[str] = ("",)) -> List[str]:
    """The GRAPH_SUBSCRIPTIONS the master does not list yet, as `node topic`, of the robot graph in
    each namespace ("": sim.launch's, "/mailbot2": fleet_sim.launch's second robot)."""
    import xmlrpc.client
    try:
        _, _, (_, subscribed, _) = xmlrpc.client.ServerProxy(uri).getSystemState("/mailbot_mission")
    except (OSError, xmlrpc.client.Error):
        return ["the master"]
    subscribers = {topic: set(nodes) for topic, nodes in subscribed}
    return [f"{ns}{node} {ns}{topic}" for ns in namespaces for topic, node in GRAPH_SUBSCRIPTIONS
            if ns + node not in subscribers.get(ns + topic, ())]


def unpause(service: str = "/mailbot_sim/unpause") -> None:
    """Let the simulator's time run (sim.launch paused:=true)."""
    import rospy
    from std_srvs.srv import Empty
    rospy.wait_for_service(service, timeout=10.0)
    rospy.ServiceProxy(service, Empty)()


def _run_missions(spec: MissionSpec, listener: _Listener, launch: subprocess.Popen, wall0: float) -> str:
    next_id = 1
    for i, (sender, receiver) in enumerate(spec.missions):
        ready = listener.now + spec.gap_s if i else spec.request_at
        wait_for(lambda: listener.now >= ready or launch.poll() is not None, 60.0)
        listener.send_mission(sender, receiver, next_id)
        next_id += 2
        done = wait_for(lambda: listener.watch is None or launch.poll() is not None
                     or listener.now > spec.sim_timeout, max(1.0, spec.wall_timeout - (time.monotonic() - wall0)))
        if launch.poll() is not None:
            return f"roslaunch exited with {launch.returncode} during mission {i + 1}"
        if not done or listener.watch is not None:
            what = "simulated" if listener.now > spec.sim_timeout else "wall"
            return f"timeout ({what} time) during mission {i + 1} ({sender} -> {receiver})"
    return "all missions delivered"


def summary_lines(result: MissionResult, top: int = 6) -> List[str]:
    """The one-screen summary printed at the end of a run."""
    s = result.summary
    kinds = ", ".join(f"{k} {n}" for k, n in list(s.actions_by_kind.items())[:top]) or "none"
    plans = ", ".join(f"{g}/{p} {n}" for (g, p), n in list(s.plan_usage.items())[:top]) or "none"
    cycle = s.cycle_length_median_ms
    period = s.perception_period_median_ms
    return [
        "=" * 72,
        f"result:        {'DELIVERED' if result.delivered else 'NOT DELIVERED'} "
        f"({result.completed}/{result.completed + (0 if result.delivered else 1)} missions; {result.reason})",
        f"mission time:  {result.sim_time:.1f} s simulated, {result.wall_time:.1f} s wall",
        f"distance:      {s.distance_m:.2f} m",
        f"cycles:        {s.cycles} (median {cycle:.3f} ms; perceptions every {period:.1f} ms median)"
        if cycle is not None and period is not None else f"cycles:        {s.cycles}",
        f"actions:       {s.actions}: {kinds}",
        f"plans:         {s.plan_executions}: {plans}",
        f"battery lows:  {s.battery_lows}, watchdog overflows {s.watchdog_overflows}, "
        f"spiral searches {s.spiral_searches}",
        f"bag:           {result.bag}" if result.bag else "bag:           (not recorded)",
        "=" * 72,
    ]


def spec_missions(pairs: Sequence[str]) -> Tuple[Tuple[str, str], ...]:
    """["post1:post4", ...] -> (("post1", "post4"), ...)."""
    out = []
    for p in pairs:
        a, sep, b = p.partition(":")
        if not sep or not a or not b:
            raise ValueError(f"mission '{p}' is not SENDER:RECEIVER")
        out.append((a, b))
    return tuple(out)


__all__ = ["MissionSpec", "MissionResult", "run", "summary_lines", "spec_missions", "RECORDED_TOPICS"]
