"""The dispatcher's decisions, on plain data: which robot gets which request, and what to tell it.

Every event (a request, a cancel, a robot's report or progress, the clock) goes through one method
that first commits each state change to the store, then returns the messages to send (`Send`) for
the node to publish. Nothing here talks to ROS, so it is tested on a real SQLite file alone.

Choice (issue 15): the oldest urgent request first, else the oldest; among the idle robots whose
battery covers the trip (robot -> sender -> receiver -> nearest dock, at `drain_per_cost` of charge
per unit of A* cost, plus `reserve`), the one with the least A* cost, counting `in_the_way` for
each other robot standing on its way to the sender (parked after a delivery, charging on a dock:
the traffic manager sends it round or waits). When none covers it, idle robots go to charge first,
each at the nearest free dock (one robot per dock).

When one robot only is idle and several requests wait (of the head's priority), it takes the one of
the first `lookahead` + 1 whose sender it reaches soonest, an older one passed over at most
`max_skips` times: a busy fleet otherwise drove each robot to the oldest request wherever it was.

A busy robot whose trip ends near the sender may get there sooner than the best idle one: then the
request waits for it (`wait_for_busy`; each busy robot waited for by one request at a time), and the
requests behind it may go to the idle robots. With three robots half busy on the tunnels map, the
nearest idle robot was on average no nearer than the one idle longest (fleet bench, seeds 0-2: 6.0
to 6.5 posts to the sender, first idle 5.6 to 6.3): most requests came while one robot only was idle.
"""
from __future__ import annotations

import heapq
from dataclasses import dataclass, fields
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from jasonpy import wire

from mailbot_perception.maps import Map

from .model import MAX_ATTEMPTS, TERMINAL, Priority, Request, ServiceError, State
from .routes import RouteCosts
from .store import RequestStore

MISSION = "collectAndDeliverMail"


@dataclass(frozen=True)
class Send:
    """One message for a robot's inbox: performative and a ground literal (jasonpy.wire text)."""
    robot: str
    performative: str
    content: str


@dataclass(frozen=True)
class Config:
    robot_timeout: float = 60.0     # s without any report before a robot is marked lost
    drain_per_cost: float = 0.02    # charge ratio used per unit of A* cost
    reserve: float = 0.15           # charge ratio left when the trip (and the way to a dock) is done
    speed: float = 0.25             # A* cost units per second, for the estimated times
    max_attempts: int = MAX_ATTEMPTS
    # where a charge ends: the battery translator's battery(full) threshold. A trip that needs more
    # can never be done; a robot above it that does not cover a trip must not be sent to charge
    # (mailbot.asl's chargeBattery has no plan for a full battery away from the dock).
    full: float = 0.99
    # Give missions only to robots whose reasoner process (URI) is in the store: after a restart of
    # the dispatcher, that is what tells a mission the robot finished from one it forgot (the node).
    track_reasoners: bool = False
    aside_timeout: float = 300.0    # s a robot sent off another's way may take before it may have missions again
    in_the_way: float = 4.0         # cost added per other robot standing on a robot's way to the sender
    wait_for_busy: bool = True      # a request waits for a busy robot that gets to its sender sooner
    stop_cost: float = 2.0          # cost for a stop at a post (pick-up, delivery), for a busy robot's time left
    lookahead: int = 4              # queued requests looked at when the oldest waits for a busy robot
    # one idle robot and several queued requests of the head's priority: it takes the one whose sender
    # is nearest among the first `lookahead` + 1, the older ones passed over at most `max_skips` times
    max_skips: int = 2

    def __post_init__(self) -> None:
        for name in ("robot_timeout", "drain_per_cost", "speed"):
            if not getattr(self, name) > 0:
                raise ServiceError(f"{name} must be > 0, not {getattr(self, name)}")
        if not 0 <= self.reserve < self.full <= 1:
            raise ServiceError(f"reserve and full must be 0 <= reserve < full <= 1, not {self.reserve} and {self.full}")
        if self.max_attempts < 1:
            raise ServiceError(f"max_attempts must be >= 1, not {self.max_attempts}")
        if self.lookahead < 0:
            raise ServiceError(f"lookahead must be >= 0, not {self.lookahead}")
        if self.max_skips < 0:
            raise ServiceError(f"max_skips must be >= 0, not {self.max_skips}")
        for name in ("aside_timeout", "in_the_way", "stop_cost"):
            if not getattr(self, name) >= 0:
                raise ServiceError(f"{name} must be >= 0, not {getattr(self, name)}")

    @classmethod
    def from_params(cls, get: Callable[[str, Any], Any], **fixed: Any) -> "Config":
        """A Config from `get(name, default)` (the node's private params, ~NAME) for every field not
        in `fixed`; a value of the wrong type is refused naming the param (ServiceError)."""
        values = dict(fixed)
        for f in fields(cls):
            if f.name not in values:
                kind = f.type if isinstance(f.type, str) else f.type.__name__
                values[f.name] = _param_value(f.name, kind, get(f.name, f.default))
        return cls(**values)


def _param_value(name: str, kind: str, value: Any) -> Any:
    # a YAML param arrives typed; a bool is refused where a number is due (True is an int to Python)
    ok = {"bool": isinstance(value, bool),
          "int": isinstance(value, int) and not isinstance(value, bool),
          "float": isinstance(value, (int, float)) and not isinstance(value, bool)}[kind]
    if not ok:
        raise ServiceError(f"~{name} must be {'a ' + kind if kind != 'int' else 'an int'}, not {value!r}")
    return float(value) if kind == "float" else value


@dataclass
class Robot:
    name: str
    last_seen: float
    post: Optional[str] = None
    battery: Optional[float] = None
    lost: bool = False
    request: Optional[int] = None          # the request it holds
    charging_at: Optional[str] = None      # the dock the dispatcher sent it to
    foreign: Optional[Tuple[str, str]] = None   # a mission it runs that is not the service's
    reconciled: bool = True                # False until it said what it is doing (after a restart)
    told_have_mail: bool = False           # its agent believes haveMail[source(dispatcher)]
    # True when its reasoner is the process the store last saw (the same URI): it has not forgotten
    # anything, so a mission it no longer has is one it finished; None while not known.
    same_reasoner: Optional[bool] = None
    needs_person: Optional[str] = None     # why it stopped for good (a cliff edge): no missions until it is back
    # the traffic manager asked it to give way: (post to move to, post it was parked on), until it is sent
    give_way: Optional[Tuple[str, Optional[str]]] = None
    moving_aside: Optional[str] = None     # the post it was sent to off another robot's way, until it arrives
    aside_since: float = 0.0

    @property
    def available(self) -> bool:
        return (not self.lost and self.reconciled and self.request is None and self.charging_at is None
                and self.foreign is None and self.needs_person is None and self.post is not None
                and self.battery is not None and self.moving_aside is None)


class Dispatcher:
    def __init__(self, store: RequestStore, map_: Map, robots: Sequence[str], config: Config, now: float) -> None:
        if not robots:
            raise ServiceError("the fleet is empty: give at least one robot name")
        if len(set(robots)) != len(robots):
            raise ServiceError(f"robot names given twice: {list(robots)}")
        for name in robots:
            if not wire.is_atom_name(name):
                raise ServiceError(f"robot name {name!r} is not an AgentSpeak atom (the agent's name)")
        self.store, self.map, self.config = store, map_, config
        self.costs = RouteCosts(map_)
        self.costs.warm()
        self.robots: Dict[str, Robot] = {n: Robot(n, now) for n in robots}
        self.open: Dict[int, Request] = {}
        self.changed: List[Request] = []       # committed since the caller last took them (take_changed)
        self._queue: List[Tuple[Tuple[int, float, int], int]] = []
        self._skipped: Dict[int, int] = {}     # request -> times a newer one went first (pick_request)
        self._reasoners = store.reasoners()
        for r in store.all([s for s in State if s not in TERMINAL]):
            self._load(r, now)

    def _load(self, r: Request, now: float) -> None:
        self.open[r.id] = r
        gone = [p for p in (r.sender, r.receiver) if p not in self.map.posts]
        if gone:   # the map changed while the dispatcher was down
            self._move(r, State.FAILED, f"post {gone[0]} is not on map '{self.map.name}' any more", now)
            return
        if r.state is State.QUEUED:
            heapq.heappush(self._queue, (r.queue_key(), r.id))
            return
        robot = self.robots.get(r.robot)
        if robot is None:   # the fleet changed while the dispatcher was down
            why = f"robot '{r.robot}' is no longer in the fleet"
            if r.state is State.CARRYING:
                self._move(r, State.FAILED, f"{why}; it has the mail", now, robot=None)
            else:
                self._requeue(r, f"{why}; to be reassigned", now)
            return
        robot.request, robot.reconciled = r.id, False

    # -- requests and cancels ------------------------------------------------------------------
    def request(self, sender: str, receiver: str, requester: str, priority: Priority, now: float
                ) -> Tuple[Request, List[Send]]:
        """Store a new request (ServiceError for a bad one: nothing stored), then dispatch."""
        for role, post in (("sender", sender), ("receiver", receiver)):
            why = self.map.not_a_post(post)
            if why:
                raise ServiceError(f"{role}: {why}")
        if sender == receiver:
            raise ServiceError(f"sender and receiver are the same post ({sender})")
        if not requester.strip():
            raise ServiceError("requester must not be empty")
        r = self.store.add(sender, receiver, requester, priority, now)
        self.changed.append(r)
        self._load(r, now)
        sends = self.dispatch(now)
        return self.open.get(r.id) or self.store.get(r.id), sends

    def cancel(self, rid: int, by: str, now: float) -> Tuple[Request, List[Send]]:
        r = self.open.get(rid)
        if r is None:
            done = self.store.get(rid)
            if done is None:
                raise ServiceError(f"no request {rid}")
            raise ServiceError(f"request {rid} is already {done.state.value}: nothing to cancel")
        if r.returning:
            raise ServiceError(f"request {rid} is already cancelled: its mail is on the way back to {r.sender}")
        if r.state is State.QUEUED:
            return self._move(r, State.CANCELLED, f"cancelled by {by} before it was assigned", now), []
        robot = self.robots[r.robot]
        stop = Send(robot.name, "unachieve", str(wire.literal(MISSION, r.sender, r.receiver)))
        if r.state is State.CARRYING:
            r = self._move(r, State.CARRYING, f"cancelled by {by} after pick-up: {robot.name} takes the mail "
                                              f"back to {r.sender}", now, returning=True)
            return r, [stop, Send(robot.name, "achieve", str(wire.literal(MISSION, r.sender, r.sender)))]
        r = self._move(r, State.CANCELLED, f"cancelled by {by} before pick-up: {robot.name} is free", now)
        robot.request = None
        return r, [stop] + self.dispatch(now)

    # -- what the robots report ----------------------------------------------------------------
    def _robot(self, name: str) -> Robot:
        robot = self.robots.get(name)
        if robot is None:
            raise ServiceError(f"unknown robot '{name}'; the fleet is {', '.join(self.robots)}")
        return robot

    def robot_seen(self, name: str, now: float, post: Optional[str] = None, battery: Optional[float] = None
                   ) -> List[Send]:
        """Any sign of life; with its post point or its charge ratio when the report has them."""
        robot = self._robot(name)
        why = self.map.not_a_post(post) if post is not None else None
        if why:
            raise ServiceError(f"robot '{name}' reports post {why}")
        if battery is not None and not 0.0 <= battery <= 1.0:
            raise ServiceError(f"robot '{name}' reports a charge ratio of {battery}, not in [0, 1]")
        robot.post = post if post is not None else robot.post
        robot.battery = battery if battery is not None else robot.battery
        robot.last_seen = now
        if robot.lost:
            robot.lost = False
            if robot.request is not None:
                robot.reconciled = False   # it holds the mail: ask what it knows before going on
        return self.dispatch(now)

    def needs_reconcile(self) -> List[str]:
        """Robots that hold a request and have not said yet what they are doing: ask them (RobotLink)."""
        return [r.name for r in self.robots.values() if not r.reconciled and not r.lost]

    def reasoner_seen(self, name: str, uri: str, now: float) -> None:
        """Where the robot's reasoner answers now; a new place is a new process (see robot_restarted)."""
        robot = self._robot(name)
        old = self._reasoners.get(name)
        if old == uri:
            if robot.same_reasoner is None:
                robot.same_reasoner = True
            return
        self.store.set_reasoner(name, uri, now)
        self._reasoners[name] = uri
        robot.same_reasoner = False
        if old is not None:
            self.robot_restarted(name, now)

    def robot_restarted(self, name: str, now: float) -> None:
        """Its reasoner started again (a new process): it has lost its beliefs, so ask it before going on."""
        robot = self._robot(name)
        robot.last_seen = now
        robot.foreign = robot.needs_person = robot.moving_aside = robot.give_way = None
        if robot.request is not None:
            robot.reconciled = False

    def take_changed(self) -> List[Request]:
        out, self.changed = self.changed, []
        return out

    def reconcile(self, name: str, mission: Optional[Tuple[str, str]], have_mail: bool, now: float) -> List[Send]:
        """What a robot reports it is doing (its mailMission, haveMail), after a restart of either side.

        A robot busy with its request keeps it; one that lost it (its reasoner restarted) is sent it
        again, with `tell haveMail` when the mail was already on board."""
        robot = self._robot(name)
        robot.reconciled, robot.last_seen = True, now
        r = self.open.get(robot.request) if robot.request is not None else None
        if r is None:
            robot.foreign = mission
            return self.dispatch(now)
        sends: List[Send] = []
        finished = (mission is None and not have_mail and robot.same_reasoner
                    and r.state in (State.COLLECTING, State.CARRYING))
        if finished:
            # the same reasoner, which took the mission, no longer has it: only its completion removes
            # mailMission (a failure or a battery stop leaves it), so it was done while nobody listened
            end = State.CANCELLED if r.returning else State.DELIVERED
            self._move(r, end, f"{name} finished it while the dispatcher was away (the same reasoner no "
                                f"longer has the mission)", now)
            robot.request = None
        elif mission == (r.sender, r.destination):
            state = State.CARRYING if have_mail else r.state
            self._move(r, state, f"{name} reports it is still on it" + (", the mail on board" if have_mail else ""),
                       now)
        else:
            if mission is not None:   # a mission of someone else's: stop it, ours comes first
                sends.append(Send(name, "unachieve", str(wire.literal(MISSION, *mission))))
            on_board = have_mail or r.state is State.CARRYING
            state = State.CARRYING if on_board else r.state
            r = self._move(r, state, f"re-sent to {name}, which had lost it"
                                     + (" (the mail is on board)" if on_board else ""), now)
            sends += self._mission_messages(name, r, on_board)
        return sends + self.dispatch(now)

    def mission_started(self, name: str, sender: str, receiver: str, now: float) -> List[Send]:
        robot = self._robot(name)
        robot.last_seen = now
        r = self._held(robot)
        if r is not None and r.state is State.ASSIGNED and (sender, receiver) == (r.sender, r.destination):
            self._move(r, State.COLLECTING, f"{name} took the mission", now)
        return []

    def mail_collected(self, name: str, sender: str, now: float) -> List[Send]:
        robot = self._robot(name)
        robot.last_seen = now
        r = self._held(robot)
        if r is not None and r.state in (State.ASSIGNED, State.COLLECTING) and sender == r.sender:
            eta = now + self.costs.cost(r.sender, r.destination) / self.config.speed
            self._move(r, State.CARRYING, f"{name} collected the mail at {sender}", now,
                       eta_pickup=now, eta_delivery=eta)
        return []

    def mail_delivered(self, name: str, post: str, now: float, sender: Optional[str] = None) -> List[Send]:
        """`sender`, when the report names it (missionComplete), must be the held request's and its
        mail on board: the missionComplete after a delivery may come once the robot holds its next
        request, which may be from the same sender to the same post (fleet bench seed 9: such a
        request was marked delivered at once, its mail never collected)."""
        robot = self._robot(name)
        robot.last_seen = now
        if robot.foreign is not None and post == robot.foreign[1]:
            robot.foreign = None
            return self.dispatch(now)
        r = self._held(robot)
        if r is None or post != r.destination or (sender is not None and (sender != r.sender
                                                                          or r.state is not State.CARRYING)):
            return []
        if r.returning:
            self._move(r, State.CANCELLED, f"{name} brought the mail back to {post}", now, eta_delivery=now)
        else:
            self._move(r, State.DELIVERED, f"{name} delivered the mail to {post}", now, eta_delivery=now)
        robot.request = None
        sends = []
        if robot.told_have_mail:   # the plan's -haveMail removes only the agent's own belief
            robot.told_have_mail = False
            sends.append(Send(name, "untell", "haveMail"))
        return sends + self.dispatch(now)

    def mission_failed(self, name: str, reason: str, now: float, needs_person: bool = False) -> List[Send]:
        """The robot reports its mission failed: reassigned (the same robot if it has the mail), at most
        max_attempts assignments in all, then the request is failed with the reason.

        `needs_person`: the robot stopped for good (it abandoned its mission at a cliff edge): it gets
        nothing more until a person sets it down or restarts it; its request goes to another robot,
        or waits with it when the mail is on board."""
        robot = self._robot(name)
        robot.last_seen = now
        if needs_person:
            robot.needs_person = reason
        r = self._held(robot)
        if r is None:
            if robot.moving_aside is not None:   # its goTo off another's way failed: it is idle again
                robot.moving_aside = None
                return self.dispatch(now)
            return []
        if needs_person and r.state is State.CARRYING:
            self._move(r, State.CARRYING, f"{name}: {reason}; the mail is on board: waiting for a person", now)
            return []
        if r.attempts >= self.config.max_attempts:
            self._move(r, State.FAILED, f"{name}: {reason}; gave up after {r.attempts} attempts", now)
            robot.request = None
            return self.dispatch(now)
        if r.state is State.CARRYING:
            r = self._move(r, State.CARRYING, f"{name}: {reason}; re-sent (the mail is on board)", now,
                           attempts=r.attempts + 1)
            return self._mission_messages(name, r, True)
        robot.request = None
        self._requeue(r, f"{name}: {reason}; to be reassigned", now)
        return self.dispatch(now)

    def back_in_service(self, name: str, now: float) -> List[Send]:
        """A person set the robot down again: it may take missions; one it holds is asked about first."""
        robot = self._robot(name)
        robot.last_seen = now
        if robot.needs_person is not None:
            robot.needs_person = None
            if robot.request is not None:
                robot.reconciled = False
        return self.dispatch(now)

    def charging(self, name: str, dock: str, now: float) -> List[Send]:
        """The robot went to charge by itself (its battery ran low): that dock is taken until it undocks."""
        robot = self._robot(name)
        robot.last_seen = now
        if dock in self.map.docks:
            robot.charging_at = dock
        return []

    def charged(self, name: str, now: float) -> List[Send]:
        """The robot left its dock charged."""
        robot = self._robot(name)
        robot.charging_at, robot.last_seen = None, now
        return self.dispatch(now)

    def give_way(self, name: str, to: str, waiter: str, now: float) -> List[Send]:
        """The traffic manager asks robot `name`, parked on the way of `waiter`, to move to post `to`.
        It is sent there (`achieve goTo(to,1)`) once it is idle, if it still stands where it was asked;
        it takes no mission until it reports it arrived (or aside_timeout passed)."""
        robot = self._robot(name)
        why = self.map.not_a_post(to)
        if why:
            raise ServiceError(f"give way: robot '{name}' asked to move to {why}")
        if robot.moving_aside is None:
            robot.give_way = (to, robot.post)   # post None: not seen yet (the dispatcher just started)
        return self.dispatch(now)

    def arrived(self, name: str, post: str, now: float) -> List[Send]:
        """The robot's goTo reached `post` (its progress report goTo(arrived,POST))."""
        robot = self._robot(name)
        robot.last_seen = now
        if robot.moving_aside == post:
            robot.moving_aside = None
            return self.dispatch(now)
        return []

    def _send_aside(self, now: float) -> List[Send]:
        sends = []
        for robot in self.robots.values():
            if robot.give_way is None:
                continue
            to, parked_on = robot.give_way
            if (parked_on is not None and robot.post != parked_on) or robot.request is not None:
                robot.give_way = None      # it moved, or took a mission, which moves it anyway
            elif robot.available:
                robot.give_way, robot.moving_aside, robot.aside_since = None, to, now
                sends.append(Send(robot.name, "achieve", str(wire.literal("goTo", to, 1))))
        return sends

    def tick(self, now: float) -> List[Send]:
        """Marks robots silent for robot_timeout lost; their requests without the mail on board are reassigned."""
        for robot in self.robots.values():
            if robot.moving_aside is not None and now - robot.aside_since > self.config.aside_timeout:
                robot.moving_aside = None
            if robot.lost or now - robot.last_seen <= self.config.robot_timeout:
                continue
            robot.lost = True
            robot.charging_at = robot.moving_aside = robot.give_way = None
            r = self._held(robot)
            if r is None:
                continue
            why = f"{robot.name} silent for {now - robot.last_seen:.0f} s (lost)"
            if r.state is State.CARRYING:
                self._move(r, State.CARRYING, f"{why}; the mail is on board: waiting for it to report again", now)
                continue
            robot.request = None
            if r.attempts >= self.config.max_attempts:
                self._move(r, State.FAILED, f"{why}; gave up after {r.attempts} attempts", now)
            else:
                self._requeue(r, f"{why}; to be reassigned", now)
        return self.dispatch(now)

    def _held(self, robot: Robot) -> Optional[Request]:
        return self.open.get(robot.request) if robot.request is not None else None

    # -- choosing --------------------------------------------------------------------------------
    def dispatch(self, now: float) -> List[Send]:
        """Assign queued requests, head first, while an idle robot can take the head."""
        sends: List[Send] = []
        while True:
            step = self.decide_once(now)
            if step is None:
                return sends + self._send_aside(now)
            sends += step

    def decide_once(self, now: float) -> Optional[List[Send]]:
        """One decision about the head of the queue (assign it, send a robot to charge, or fail it),
        committed; None when there is nothing to decide (no queued request, no idle robot, no free dock).
        When the head waits for a busy robot (`wait_for_busy`), the next requests are looked at."""
        head = self._head()
        idle = [r for r in self.robots.values()
                if r.available and (r.same_reasoner is not None or not self.config.track_reasoners)]
        if head is None or not idle:
            return None
        oldest, head = head, self.pick_request(head, idle)
        decision = self.choose(head, idle)
        if decision is None:
            self._move(head, State.FAILED, "no robot's full battery covers this trip "
                                           f"({head.sender} -> {head.receiver}) with the reserve", now)
            return []
        robot, charge_dock = decision
        if robot is None:
            return None   # nobody covers it and every dock is taken: wait
        if charge_dock is not None:
            robot.charging_at = charge_dock
            return [Send(robot.name, "tell", str(wire.literal("dockStation", charge_dock))),
                    Send(robot.name, "achieve", "chargeBattery")]
        promised: set = set()
        busy = self.sooner_busy(head, robot, promised)
        if busy is None:
            if head is not oldest:
                self._passed_over(head)
            return self._assign(head, robot, now)   # its heap entry is skipped once assigned (_head)
        promised.add(busy)
        return self._behind_the_head(idle, promised, now)

    def pick_request(self, head: Request, idle: Sequence[Robot]) -> Request:
        """The request the one idle robot takes: of the first `lookahead` + 1 queued of the head's
        priority, the one whose sender it reaches at the least cost (ties: the oldest), when it covers
        it; the head when several robots are idle or a request ahead was passed over `max_skips`
        times. Busy, three robots on the tunnels map were each sent to the oldest request whatever
        its distance (fleet bench seed 0: 16 requests queued, empty legs as long as first idle's)."""
        if len(idle) != 1:
            return head
        robot = idle[0]
        firsts = [self.open.get(rid) for _, rid in heapq.nsmallest(self.config.lookahead + 1, self._queue)]
        firsts = [r for r in firsts if r is not None and r.state is State.QUEUED and r.priority is head.priority]
        def reach(r: Request) -> float:
            return self.costs.cost(robot.post, r.sender) + self.in_the_way(robot, r.sender)

        best, best_cost = head, reach(head)
        for r in firsts:
            if self._skipped.get(r.id, 0) >= self.config.max_skips:
                break               # it, or one ahead, has waited long enough: the oldest of them goes
            cost = reach(r)
            if cost < best_cost and self.choose(r, idle) == (robot, None):
                best, best_cost = r, cost
        return best

    def _passed_over(self, taken: Request) -> None:
        """Count a pass for each queued request of the window older than `taken`."""
        for _, rid in heapq.nsmallest(self.config.lookahead + 1, self._queue):
            r = self.open.get(rid)
            if r is not None and r.state is State.QUEUED and r.queue_key() < taken.queue_key():
                self._skipped[r.id] = self._skipped.get(r.id, 0) + 1

    def _behind_the_head(self, idle: Sequence[Robot], promised: set, now: float) -> Optional[List[Send]]:
        """The oldest request after the head that an idle robot should take now (none waits for a
        busy robot not already waited for), or None."""
        later = [rid for _, rid in heapq.nsmallest(self.config.lookahead + 1, self._queue)][1:]
        for rid in later:
            r = self.open.get(rid)
            if r is None or r.state is not State.QUEUED:
                continue
            decision = self.choose(r, idle)
            if decision is None or decision[0] is None or decision[1] is not None:
                continue   # its turn comes at the head
            busy = self.sooner_busy(r, decision[0], promised)
            if busy is None:
                return self._assign(r, decision[0], now)   # its heap entry is skipped once assigned
            promised.add(busy)
        return None

    def choose(self, r: Request, idle: Sequence[Robot]) -> Optional[Tuple[Optional[Robot], Optional[str]]]:
        """(robot, None) to assign; (robot, dock) to send it charging first; (None, None) to wait;
        None when no robot could ever do the trip."""
        trip = self.costs.cost(r.sender, r.destination)
        after = self._to_dock(r.destination)
        full_need = self.config.drain_per_cost * (trip + after) + self.config.reserve
        best: Optional[Tuple[float, str, Robot]] = None
        cheapest: Optional[Tuple[float, str, Robot]] = None
        for robot in idle:
            cost = self.costs.cost(robot.post, r.sender) + trip
            need = self.config.drain_per_cost * (cost + after) + self.config.reserve
            key = (cost + self.in_the_way(robot, r.sender), robot.name, robot)
            if robot.battery >= need and (best is None or key[:2] < best[:2]):
                best = key
            if cheapest is None or key[:2] < cheapest[:2]:
                cheapest = key
        if best is not None:
            return best[2], None
        if full_need > self.config.full:
            return None
        robot = cheapest[2]
        dock = self.costs.nearest(robot.post, self._free_docks())
        return (robot, dock) if dock is not None else (None, None)

    def in_the_way(self, robot: Robot, post: str) -> float:
        """`in_the_way` for each other robot standing on a post of `robot`'s A* way to `post` (its
        own post left out): the traffic manager makes it wait or go round."""
        if robot.post == post:
            return 0.0
        way = set(self.costs.route(robot.post, post)[1:])
        return self.config.in_the_way * sum(1 for o in self.robots.values()
                                            if o is not robot and not o.lost and o.post in way)

    def sooner_busy(self, r: Request, idle_robot: Robot, promised: set) -> Optional[str]:
        """A busy robot (not in `promised`) that reaches r's sender, after the trip it is on, at a
        lower cost than `idle_robot` (with what is in its way), and whose battery covers both; None
        when there is none or `wait_for_busy` is off."""
        if not self.config.wait_for_busy:
            return None
        c = self.config
        beat = self.costs.cost(idle_robot.post, r.sender) + self.in_the_way(idle_robot, r.sender)
        trip = self.costs.cost(r.sender, r.destination) + self._to_dock(r.destination)
        best: Optional[Tuple[float, str]] = None
        for b in self.robots.values():
            held = self._held(b)
            if (held is None or b.name in promised or b.lost or not b.reconciled or b.needs_person
                    or b.post is None or b.battery is None or held.returning):
                continue
            if held.state is State.CARRYING:
                left = self.costs.cost(b.post, held.destination) + c.stop_cost
            else:
                left = (self.costs.cost(b.post, held.sender) + self.costs.cost(held.sender, held.destination)
                        + 2 * c.stop_cost)
            then = self.costs.cost(held.destination, r.sender)
            eta = left + then
            if eta >= beat or b.battery < c.drain_per_cost * (left + then + trip) + c.reserve:
                continue
            if best is None or (eta, b.name) < best:
                best = (eta, b.name)
        return None if best is None else best[1]

    def _to_dock(self, post: str) -> float:
        if not self.map.docks:
            return 0.0
        return min(self.costs.cost(post, d) for d in self.map.docks)

    def _free_docks(self) -> List[str]:
        taken = {r.charging_at for r in self.robots.values()}
        return [d for d in self.map.docks if d not in taken]

    def _head(self) -> Optional[Request]:
        while self._queue:
            rid = self._queue[0][1]
            r = self.open.get(rid)
            if r is not None and r.state is State.QUEUED:
                return r
            heapq.heappop(self._queue)   # cancelled or assigned since it was pushed
        return None

    def _assign(self, r: Request, robot: Robot, now: float) -> List[Send]:
        to_sender = self.costs.cost(robot.post, r.sender) / self.config.speed
        pickup = now + to_sender
        r = self._move(r, State.ASSIGNED, f"assigned to {robot.name} (at {robot.post}, battery {robot.battery:.2f}), "
                                          f"attempt {r.attempts + 1}", now, robot=robot.name,
                       attempts=r.attempts + 1, eta_pickup=pickup,
                       eta_delivery=pickup + self.costs.cost(r.sender, r.destination) / self.config.speed)
        robot.request = r.id
        self._skipped.pop(r.id, None)
        return self._mission_messages(robot.name, r, False)

    def _mission_messages(self, name: str, r: Request, have_mail: bool) -> List[Send]:
        sends = []
        free = self._free_docks() or list(self.map.docks)
        dock = self.costs.nearest(r.destination, free)
        if dock is not None:
            sends.append(Send(name, "tell", str(wire.literal("dockStation", dock))))
        if have_mail:
            sends.append(Send(name, "tell", "haveMail"))
            self.robots[name].told_have_mail = True
        sends.append(Send(name, "achieve", str(wire.literal(MISSION, r.sender, r.destination))))
        return sends

    # -- state changes: committed first --------------------------------------------------------
    def _requeue(self, r: Request, reason: str, now: float) -> Request:
        r = self._move(r, State.QUEUED, reason, now, robot=None, eta_pickup=None, eta_delivery=None)
        heapq.heappush(self._queue, (r.queue_key(), r.id))
        return r

    def _move(self, r: Request, state: State, reason: str, now: float, **changes) -> Request:
        new = r.moved(state, reason, now, **changes)
        self.store.save(new)
        self.changed.append(new)
        if new.finished:
            self.open.pop(new.id, None)
        else:
            self.open[new.id] = new
        return new

    def queued(self) -> int:
        return sum(1 for r in self.open.values() if r.state is State.QUEUED)
