"""A fleet in lockstep: N robots (each `lockstep.Lockstep`, the nodes' own cores) and the mail
service's dispatcher core (`mailbot_service.dispatch.Dispatcher` on a real SQLite store, fed by the
dispatcher node's own `protocol.apply_outbox`) under one simulated clock, no master.

What the dispatcher node does over ROS is done here by plain calls: each robot's outbox,
`postPoint` and `battery/charge_ratio` go to the core as they are published; the core's `Send`s go,
as `protocol.inbox_text`, to the robot's inbox after the step that made them (a publish is not a
call into the reasoner's cycle). The dispatcher ticks once a second of sim time (lost robots).

Measured: for each request when it was made, picked up (the first `carrying`) and delivered, how many
times a robot said `mailUpdate(delivered, ...)` for it (exactly once is the target) and
robot-to-robot collisions (`fleet.Contacts`) and, with `traffic=True`, the traffic manager's
deadlocks: detected, broken, and left unbroken at the end. `policy="first_idle"` runs the baseline of the fleet
trials: the robot idle longest that covers the trip, whatever its distance.
"""
from __future__ import annotations

import logging
import random
import statistics
import tempfile
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from mailbot_agent.progress import describe_message
from mailbot_perception.maps import Map, load_map, maps_dir
from mailbot_perception.navigation import parse_post_point
from mailbot_perception.qr_camera import make_decoder
from mailbot_perception.traffic_gate import Grant
from mailbot_service.dispatch import Config, Dispatcher, Robot, Send
from mailbot_service.model import Priority, Request, ServiceError, State
from mailbot_service.protocol import MessageIds, RobotLink, apply_outbox, inbox_text
from mailbot_service.store import RequestStore
from mailbot_service.traffic import Counts, TrafficError, TrafficManager

from .fleet import Contact, Contacts, default_starts, robot_seed
from .lockstep import Digest, Lockstep, TrialSpec, default_program

_log = logging.getLogger("mailbot_sim.fleet_lockstep")

POLICIES = ("least_cost", "first_idle")
TUNNELS = maps_dir() / "tunnels.yaml"


@dataclass(frozen=True)
class FleetRobot:
    name: str
    start: str
    battery: float = 0.95


@dataclass(frozen=True)
class Job:
    """A request a person makes at sim time `at`."""
    at: float
    sender: str
    receiver: str
    urgent: bool = False


@dataclass(frozen=True)
class FleetSpec:
    robots: Tuple[FleetRobot, ...]
    jobs: Tuple[Job, ...]
    map: Path = TUNNELS
    asl: Path = field(default_factory=default_program)
    policy: str = "least_cost"
    seed: int = 0
    decoder: str = "zxing"
    traffic: bool = False             # one traffic manager core for all the robots (the nodes' ~traffic)
    # the trial's robots drain as the real Create 2 does, about 0.0025 of a charge per metre driven
    # (x2 margin); the node's default (0.02) is for the paper's Figure 6, where the battery is rigged
    dispatcher: Config = Config(drain_per_cost=0.005, reserve=0.15, speed=0.2)
    tick_s: float = 1.0               # the dispatcher's clock (lost robots)
    give_way_period: float = 5.0      # the traffic manager node's ~give_way_period: a standing ask said again
    sim_timeout: float = 3000.0       # sim s after the last request
    tick: float = 0.01


@dataclass(frozen=True)
class Outcome:
    id: int
    sender: str
    receiver: str
    state: str
    robot: Optional[str]
    created: float
    picked_up: Optional[float]        # the first change to `carrying`
    delivered_at: Optional[float]
    deliveries: int                   # mailUpdate(delivered, receiver) said for it by a robot
    pickups: int                      # mailUpdate(gotMail, sender) said for it

    @property
    def wait(self) -> Optional[float]:
        return None if self.picked_up is None else self.picked_up - self.created


@dataclass
class FleetResult:
    spec: FleetSpec
    outcomes: List[Outcome]
    collisions: List[Contact]
    stray_deliveries: int             # a robot said `delivered` holding no request of the service
    sim_time: float
    wall_time: float
    reason: str
    traffic: Optional[Counts] = None  # the traffic manager's counts (None: no traffic manager)
    deadlocks_left: int = 0           # wait-for cycles still standing at the end (never broken)
    trace_digest: str = ""            # a hash of the run's trace: equal digests, the same run

    @property
    def deadlocks_broken(self) -> int:
        return 0 if self.traffic is None else self.traffic.reroutes + self.traffic.backoffs + self.traffic.yields

    @property
    def delivered_once(self) -> int:
        return sum(1 for o in self.outcomes if o.state == State.DELIVERED.value and o.deliveries == 1)

    @property
    def all_delivered_once(self) -> bool:
        return self.delivered_once == len(self.outcomes) and self.stray_deliveries == 0

    @property
    def mean_wait(self) -> Optional[float]:
        waits = [o.wait for o in self.outcomes if o.wait is not None]
        return statistics.fmean(waits) if waits else None

    def line(self) -> str:
        wait = f"{self.mean_wait:.1f} s" if self.mean_wait is not None else "none"
        return (f"{self.spec.policy} seed {self.spec.seed}: {self.delivered_once}/{len(self.outcomes)} delivered "
                f"once, {len(self.collisions)} collisions, mean wait to pick-up {wait}, {self.sim_time:.0f} s sim "
                f"({self.wall_time:.1f} s wall){self._traffic_line()}; {self.reason}")

    def _traffic_line(self) -> str:
        if self.traffic is None:
            return ", no traffic manager"
        return (f", {self.traffic.deadlocks} deadlocks ({self.deadlocks_broken} broken, {self.deadlocks_left} left), "
                f"{self.traffic.waits} waits, {self.traffic.give_ways} give-ways ({self.traffic.step_backs} after a step back), {self.traffic.unasked} unasked moves, "
                f"{self.traffic.to_and_fro} to and fro")


class CoreClient:
    """The navigator node's `TrafficClient` without ROS: the gate's question as a call of the shared
    manager core, a refused request (TrafficError) answered as the node's service answers it.
    `record(robot, question, answer)`, when given, sees each exchange (the fleet's trace digest)."""

    def __init__(self, manager: TrafficManager, robot: str,
                 record: Optional[Callable[[str, str, str], None]] = None) -> None:
        self.manager = manager
        self.robot = robot
        self.record = record

    def __call__(self, at: str, nxt: str, destination: str) -> Grant:
        try:
            a = self.manager.reserve(self.robot, at, nxt, destination)
            grant = Grant(a.granted, a.next, a.route, a.reason)
        except TrafficError as err:
            _log.warning("navigator %s: traffic manager refused %s -> %s: %s", self.robot, at, nxt or "(stay)", err)
            grant = Grant(False, reason=str(err))
        if self.record is not None:
            self.record(self.robot, f"{at} {nxt} {destination}", f"{grant.granted} {grant.next} {grant.route}")
        return grant


class FirstIdleDispatcher(Dispatcher):
    """The baseline: the head of the queue goes to the robot idle longest among those whose battery
    covers the trip (ties by fleet order), not to the nearest. Everything else is the real core's."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.idle_since: Dict[str, float] = {name: 0.0 for name in self.robots}

    def choose(self, r: Request, idle: Sequence[Robot]):
        order = sorted(idle, key=lambda rb: (self.idle_since.get(rb.name, 0.0), list(self.robots).index(rb.name)))
        for robot in order:
            decision = super().choose(r, [robot])
            if decision is not None and decision[0] is robot and decision[1] is None:
                return decision
        return super().choose(r, idle)   # nobody covers it: the real core's charging rule

    def sooner_busy(self, r: Request, idle_robot: Robot, promised: set) -> Optional[str]:
        return None   # the baseline never keeps a request for a busy robot

    def pick_request(self, head: Request, idle: Sequence[Robot]) -> Request:
        return head   # the baseline takes the oldest request, wherever its sender

    def mail_delivered(self, name: str, post: str, now: float, sender: Optional[str] = None) -> List[Send]:
        self._mark(name, now)
        return super().mail_delivered(name, post, now, sender=sender)

    def mission_failed(self, name: str, reason: str, now: float, needs_person: bool = False) -> List[Send]:
        self._mark(name, now)
        return super().mission_failed(name, reason, now, needs_person)

    def _mark(self, name: str, now: float) -> None:
        # before the core reassigns: the robot is idle from now on, unless it keeps its request
        if name in self.robots:
            self.idle_since[name] = now


class FleetLockstep:
    """One run of a FleetSpec; `run()` once. `traffic`: the traffic manager's core, shared by every
    robot's navigator (each through its own TrafficGate); by default one on the spec's map when
    `spec.traffic`, else none (robots may meet on a tape)."""

    def __init__(self, spec: FleetSpec, db_path: Optional[Path] = None, traffic: Optional[TrafficManager] = None,
                 emit: Optional[Callable[[str], None]] = None, decoder=None) -> None:
        if spec.policy not in POLICIES:
            raise ValueError(f"policy must be one of {', '.join(POLICIES)}, not {spec.policy!r}")
        if not spec.give_way_period > 0:
            raise ValueError(f"give_way_period must be > 0 s, not {spec.give_way_period}")
        self.spec = spec
        self.emit = emit
        self.now = 0.0
        self.map: Map = load_map(str(spec.map))
        self._tmp = None
        if db_path is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="fleet-lockstep-")
            db_path = Path(self._tmp.name) / "requests.db"
        self.store = RequestStore(db_path)
        names = [r.name for r in spec.robots]
        cls = FirstIdleDispatcher if spec.policy == "first_idle" else Dispatcher
        self.dispatcher = cls(self.store, self.map, names, spec.dispatcher, 0.0)
        self.links = {n: RobotLink(n) for n in names}
        self.new_id = MessageIds(1)
        decoder = decoder if decoder is not None else make_decoder(spec.decoder)
        dock = self.map.docks[0] if self.map.docks else next(iter(self.map.posts))
        if traffic is None and spec.traffic:
            traffic = TrafficManager(self.map)
        self.traffic = traffic
        self.members: Dict[str, Lockstep] = {}
        # the fleet's own part of the trace (each member hashes its actions and outbox): requests,
        # inbox texts, the traffic manager's answers and give-ways, collisions, all with sim time
        self._digest = Digest()
        for k, r in enumerate(spec.robots):
            member = Lockstep(TrialSpec(missions=(), dock=dock, map=spec.map, asl=spec.asl, start=r.start,
                                        battery=r.battery, seed=robot_seed(spec.seed, k), agent_name=r.name,
                                        trusted=("user", "dispatcher"), decoder=spec.decoder),
                              decoder=decoder,
                              traffic=CoreClient(traffic, r.name, self._record) if traffic else None)
            member.tap = self._tap_for(r.name)
            self.members[r.name] = member
        self.contacts = Contacts(log=self._collided)
        self.outgoing: List[Send] = []
        self.deliveries: Dict[int, int] = {}
        self.pickups: Dict[int, int] = {}
        self.stray_deliveries = 0
        self.ids: List[int] = []

    # ---------------------------------------------------------------- the trace

    def _record(self, robot: str, question: str, answer: str) -> None:
        self._digest.add(self.now, f"{robot}/reserve", f"{question} -> {answer}")

    def _collided(self, text: str) -> None:
        self._digest.add(self.now, "collision", text)
        self._say(f"COLLISION {text}")

    def trace_digest(self) -> str:
        """The fleet's trace and every robot's, in fleet order, as one hash."""
        whole = Digest()
        whole.add(0.0, "fleet", self._digest.hexdigest())
        for name, member in self.members.items():
            whole.add(0.0, name, member.trace_digest())
        return whole.hexdigest()

    # ---------------------------------------------------------------- the robots' side

    def _tap_for(self, name: str) -> Callable[[str, object], None]:
        def tap(topic: str, value) -> None:
            try:
                if topic == "outbox":
                    self._count(name, str(value))
                    sends = apply_outbox(self.dispatcher, self.links[name], str(value), self.now)
                elif topic == "postPoint":
                    sends = self.dispatcher.robot_seen(name, self.now, post=parse_post_point(str(value))[0])
                else:
                    sends = self.dispatcher.robot_seen(name, self.now, battery=min(1.0, max(0.0, float(value))))
            except ValueError as err:   # as the node: logged, nobody waits for it
                _log.warning("[%.2f] dispatcher: /%s/%s: %s", self.now, name, topic, err)
                return
            self.outgoing += sends
        return tap

    def _count(self, name: str, text: str) -> None:
        """Deliveries and pick-ups as the robot says them, against the request it holds now."""
        try:
            p = describe_message(text)
        except ValueError:
            return
        if p.goal != "mailUpdate" or p.what not in ("delivered", "gotMail"):
            return
        rid = self.dispatcher.robots[name].request
        if rid is None:
            if p.what == "delivered":
                self.stray_deliveries += 1
            return
        counts = self.deliveries if p.what == "delivered" else self.pickups
        counts[rid] = counts.get(rid, 0) + 1
        self._say(f"{name}: {p.text} (request {rid})")

    def _give_ways(self, repeat: bool = False) -> None:
        """The traffic manager's asks to move a parked robot, to the dispatcher (the nodes' ~give_way):
        each new one as it is made, and (`repeat`, the node's ~give_way_period timer) every one still
        standing. A robot asked while busy, whose ask the dispatcher dropped when it took a mission,
        is asked again, as on the graph."""
        if self.traffic is None:
            return
        asks = self.traffic.standing_give_ways() if repeat else self.traffic.take_give_ways()
        for ask in asks:
            if ask.robot in self.dispatcher.robots:
                if not repeat:
                    self._say(f"traffic manager: {ask.reason}")
                self._digest.add(self.now, "give_way again" if repeat else "give_way", ask.reason)
                self.outgoing += self.dispatcher.give_way(ask.robot, ask.to, ask.waiter, self.now)

    def _deliver(self) -> None:
        sends, self.outgoing = self.outgoing, []
        for s in sends:
            text = inbox_text(s, self.new_id())
            self._digest.add(self.now, f"{s.robot}/inbox", text)
            self.members[s.robot].agent.arch.inbox.put(text)

    # ---------------------------------------------------------------- the run

    def run(self) -> FleetResult:
        wall0 = time.perf_counter()
        jobs = sorted(self.spec.jobs, key=lambda j: j.at)
        t_end = (jobs[-1].at if jobs else 0.0) + self.spec.sim_timeout
        next_tick, steps, reason = 0.0, 0, "sim timeout"
        next_repeat = self.spec.give_way_period
        try:
            while True:
                while jobs and self.now + 1e-9 >= jobs[0].at:
                    self._request(jobs.pop(0))
                if not jobs and self.ids and not self.dispatcher.open:
                    reason = "every request finished"
                    break
                if self.now >= t_end:
                    break
                steps += 1
                self.now = round(steps * self.spec.tick, 9)
                for member in self.members.values():
                    member.now = self.now
                    member._step(self.spec.tick)
                self.contacts.update(self.now, {n: m.sim.pose for n, m in self.members.items()})
                self._give_ways()
                if self.now + 1e-9 >= next_repeat:
                    next_repeat += self.spec.give_way_period
                    self._give_ways(repeat=True)
                if self.now + 1e-9 >= next_tick:
                    next_tick += self.spec.tick_s
                    self.outgoing += self.dispatcher.tick(self.now)
                self._deliver()
        finally:
            self.close()
        return self._result(reason, time.perf_counter() - wall0)

    def _request(self, job: Job) -> None:
        priority = Priority.URGENT if job.urgent else Priority.NORMAL
        try:
            r, sends = self.dispatcher.request(job.sender, job.receiver, "trial", priority, self.now)
        except ServiceError as err:
            _log.warning("[%.2f] request %s -> %s refused: %s", self.now, job.sender, job.receiver, err)
            return
        self.ids.append(r.id)
        self._digest.add(self.now, "request", f"{r.id} {job.sender} {job.receiver} {r.state.value} {r.robot}")
        self.outgoing += sends
        self._say(f"request {r.id}: {job.sender} -> {job.receiver}: {r.state.value}"
                  + (f" ({r.robot})" if r.robot else ""))

    def close(self) -> None:
        for member in self.members.values():
            member.driver.close()
            member.robot.close()

    def _say(self, text: str) -> None:
        if self.emit is not None:
            self.emit(f"[t={self.now:7.1f}s] {text}")

    def _result(self, reason: str, wall: float) -> FleetResult:
        outcomes = []
        for rid in self.ids:
            r = self.store.get(rid)
            picked = next((t.at for t in r.history if t.state is State.CARRYING), None)
            done = next((t.at for t in r.history if t.state is State.DELIVERED), None)
            outcomes.append(Outcome(r.id, r.sender, r.receiver, r.state.value, r.robot, r.created, picked, done,
                                    self.deliveries.get(rid, 0), self.pickups.get(rid, 0)))
        self.store.close()
        if self._tmp is not None:
            self._tmp.cleanup()
        counts = replace(self.traffic.counts) if self.traffic is not None else None
        return FleetResult(self.spec, outcomes, list(self.contacts.collisions), self.stray_deliveries,
                           self.now, wall, reason, counts, self._deadlocks_left(), self.trace_digest())

    def _deadlocks_left(self) -> int:
        """Distinct wait-for cycles among the robots still waiting when the run ended."""
        if self.traffic is None:
            return 0
        return len(self.traffic.standing_deadlocks())


def random_jobs(world_map: Map, count: int, seed: int, mean_gap_s: float = 30.0, first_at: float = 2.0,
                posts: Optional[Sequence[str]] = None) -> Tuple[Job, ...]:
    """`count` requests between distinct random posts, arriving as a Poisson stream (seeded)."""
    rng = random.Random(seed * 31 + 7)
    names = sorted(posts if posts is not None else world_map.posts)
    if len(names) < 2:
        raise ValueError("requests need at least two posts")
    jobs, at = [], first_at
    for _ in range(count):
        sender, receiver = rng.sample(names, 2)
        jobs.append(Job(round(at, 2), sender, receiver))
        at += rng.expovariate(1.0 / mean_gap_s)
    return tuple(jobs)


def default_robots(world_map: Map, count: int) -> Tuple[FleetRobot, ...]:
    """`count` robots named mailbot1..N, started on the map's docks first, then on other posts."""
    starts = default_starts(world_map)
    if count > len(starts):
        raise ValueError(f"{count} robots but the map has only {len(starts)} posts to start them on")
    return tuple(FleetRobot(f"mailbot{k + 1}", starts[k]) for k in range(count))


def run_fleet(spec: FleetSpec, **kwargs) -> FleetResult:
    return FleetLockstep(spec, **kwargs).run()


def trial_pair(seed: int, robots: int = 3, requests: int = 30, map_path: Path = TUNNELS,
               mean_gap_s: float = 90.0, traffic: bool = True) -> Tuple[FleetResult, FleetResult]:
    """One fleet trial: the same robots and requests (drawn from the seed) served by the dispatcher's
    least-cost choice and by the first-idle baseline, each run with its own traffic manager core
    shared by its robots (`traffic=False`: none); (least_cost, first_idle).

    Requests come every `mean_gap_s` on average: at 90 s, three robots on the tunnels map (about
    150 s a trip) are half busy. Much faster, the queue only grows, a robot is taken as soon as it
    is free whoever it is, and the two policies make the same choices (at 30 s: the same run)."""
    world_map = load_map(str(map_path))
    spec = FleetSpec(robots=default_robots(world_map, robots), jobs=random_jobs(world_map, requests, seed, mean_gap_s),
                     map=Path(map_path), seed=seed, traffic=traffic)
    least, first = (run_fleet(replace(spec, policy=policy)) for policy in POLICIES)
    return least, first


__all__ = ["FleetRobot", "Job", "FleetSpec", "Outcome", "FleetResult", "FleetLockstep", "FirstIdleDispatcher", "CoreClient",
           "POLICIES", "TUNNELS", "random_jobs", "default_robots", "run_fleet", "trial_pair"]
