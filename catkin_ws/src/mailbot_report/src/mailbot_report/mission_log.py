"""Statistics of a mission from the agent's topics (the paper's section 6.4): timestamped events in, a MissionSummary out.

Pure Python, no rospy: the bag report (`mailbot_report.report`) and live summaries (the demo) feed it
the same way::

    log = MissionLog()
    log.add(12.30, "perceptions", "line(center) postPoint(post3,post2)")
    log.add(12.31, "reasoningPerformance", '{"ms": 0.042, "perceptions": 1, "oldest_age_ms": 2.0}')
    log.add(12.32, "reasoningPerformance", "0.042")        # an older reasoner's bare length (ms)
    log.add(12.31, "actions", "drive(forward)")
    log.add(12.31, "outbox", "<mid7,0,tell,BROADCAST,followPath(center)>")
    log.add(12.40, "battery/charge_ratio", 0.83)
    log.add_pose(12.40, 1.5, 0.7)                             # robot position in the map frame
    s = log.summary()                                         # MissionSummary (frozen)

Topic names may carry a leading slash. Messages that cannot be parsed are counted in
`summary().malformed` (with the reason) and otherwise ignored; `add` never raises for bad content.
Perceptions and actions are read as the nodes read them (`jasonpy.wire`: ground literals); a
malformed perception message still counts for the perception period (it reached the reasoner).

Definitions (what the report's numbers mean):
- perception period: time between consecutive `perceptions` messages;
- outliers (figures 7 and 8, as the paper did, "removed using mean absolute deviation"): with m the
  mean and D the mean absolute deviation from m, a value x is an outlier when |x - m| > 3 D (one pass;
  nothing is removed when D is 0). Medians are of the values that remain;
- plan execution: an outbox message whose content is not `mailUpdate(...)`; goal = its functor,
  plan = its first argument (`-` when it has none), as the program broadcasts GOAL(PLAN, ARGS...);
- action kind: `drive(X)`, `turn(X)`, `station(X)` keep their first argument, any other action is its
  functor alone (`setDestination`);
- spiral search: a run of consecutive `drive(spiral)` actions (another action ends it);
  `spiral_actions` counts the actions themselves;
- watchdog overflow: an execution of goTo's watchdogOverflow plan;
- delivered: a `mailUpdate(delivered, ...)` milestone was sent;
- perception messages per cycle: the `perceptions` field of each cycle's `reasoningPerformance`,
  the messages that arrived since the previous cycle (1 when every message gets a cycle of its own);
- oldest perception's age: its `oldest_age_ms` field, how long the first of those messages had
  waited when the cycle took them, in ROS time (simulated time in a simulator bag, like the bag's
  stamps, and then in steps of the simulator's /clock tick), over the cycles that took at least one. Together they say whether the agent kept up: an
  age well under the perception period means no message waited for a busy reasoner. A bag from a
  reasoner that published only the bare cycle length has neither (`None`, never a made-up value);
  `cycles_without_perception_fields` counts such cycles;
- p50 / p99: nearest-rank percentiles.
"""
from __future__ import annotations

import json
import math
import statistics
from collections import Counter
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Set, Tuple, Union

from jasonpy import MessageError, Struct, parse_message, wire
from jasonpy.syntax.terms import Str, Term

OUTLIER_K = 3.0

AGENT_TOPICS = ("perceptions", "actions", "inbox", "outbox", "reasoningPerformance",
                "battery/charge_ratio")

# Which outbox message moves the mission into which phase (goal, plan) or (mailUpdate, what).
_PHASE_OF = {
    ("collectMail", "goingToSender"): "toSender",
    ("deliverMail", "goingToReceiver"): "toReceiver",
    ("batteryLow", "duringMission"): "toDock",
    ("batteryLow", "idle"): "toDock",
    ("chargeBattery", "goingToDock"): "toDock",
    ("mailUpdate", "docked"): "charging",
    ("mailUpdate", "undocked"): "idle",
    ("mailUpdate", "missionComplete"): "idle",
    ("mailUpdate", "resumingMission"): "resuming",
}
PHASES = ("idle", "toSender", "toReceiver", "toDock", "charging", "resuming")

Value = Union[str, float, int]


@dataclass(frozen=True)
class Malformed:
    t: float
    topic: str
    text: str
    reason: str


@dataclass(frozen=True)
class Milestone:
    t: float
    what: str          # gotMail, delivered, missionComplete, docked, undocked, resumingMission
    args: Tuple[str, ...]


@dataclass(frozen=True)
class Phase:
    name: str
    start: float
    end: float


@dataclass(frozen=True)
class Outliers:
    kept: Tuple[float, ...]
    removed: Tuple[float, ...]
    mean: Optional[float]
    mad: Optional[float]

    @property
    def median(self) -> Optional[float]:
        return statistics.median(self.kept) if self.kept else None


@dataclass(frozen=True)
class Spread:
    """Nearest-rank percentiles of some values (all None when there are none)."""
    n: int
    mean: Optional[float]
    p50: Optional[float]
    p99: Optional[float]
    max: Optional[float]


def spread(values: Sequence[float]) -> Spread:
    xs = sorted(values)
    if not xs:
        return Spread(0, None, None, None, None)

    def rank(q: float) -> float:
        return xs[max(0, math.ceil(q * len(xs)) - 1)]
    return Spread(len(xs), sum(xs) / len(xs), rank(0.5), rank(0.99), xs[-1])


@dataclass(frozen=True)
class MissionSummary:
    start: Optional[float]
    end: Optional[float]
    topics_seen: Tuple[str, ...]
    perceptions: int
    perception_periods_ms: Outliers
    cycles: int
    cycle_lengths_ms: Outliers
    perceptions_per_cycle: Spread              # over the cycles that say how many they took
    oldest_perception_age_ms: Spread           # over the cycles that took at least one
    cycles_without_perception_fields: int      # bare-length cycles (an older reasoner)
    actions: int
    actions_by_kind: Dict[str, int]            # most used first
    plan_executions: int
    plan_usage: Dict[Tuple[str, str], int]     # (goal, plan) -> count, most used first
    goal_usage: Dict[str, int]
    milestones: Tuple[Milestone, ...]
    missions_requested: int
    missions_complete: int
    deliveries: int
    watchdog_overflows: int
    spiral_searches: int
    spiral_actions: int
    battery_lows: int
    phases: Tuple[Phase, ...]
    battery: Tuple[Tuple[float, float], ...]   # (t, charge ratio)
    path: Tuple[Tuple[float, float, float], ...]  # (t, x, y)
    distance_m: float
    malformed: Tuple[Malformed, ...]

    @property
    def delivered(self) -> bool:
        return self.deliveries > 0

    @property
    def duration_s(self) -> float:
        return 0.0 if self.start is None else self.end - self.start

    @property
    def perception_period_median_ms(self) -> Optional[float]:
        return self.perception_periods_ms.median

    @property
    def cycle_length_median_ms(self) -> Optional[float]:
        return self.cycle_lengths_ms.median

    @property
    def perception_fields_recorded(self) -> bool:
        """Whether the bag's cycles say how many perceptions they took (a newer reasoner's)."""
        return self.perceptions_per_cycle.n > 0

    def missing(self, topics: Sequence[str] = AGENT_TOPICS) -> List[str]:
        return [t for t in topics if t not in self.topics_seen]


def remove_outliers(values: Sequence[float], k: float = OUTLIER_K) -> Outliers:
    """Drop values farther than k mean absolute deviations from the mean (one pass)."""
    values = [float(v) for v in values if math.isfinite(v)]
    if not values:
        return Outliers((), (), None, None)
    mean = sum(values) / len(values)
    mad = sum(abs(v - mean) for v in values) / len(values)
    if mad == 0.0:
        return Outliers(tuple(values), (), mean, mad)
    kept = tuple(v for v in values if abs(v - mean) <= k * mad)
    removed = tuple(v for v in values if abs(v - mean) > k * mad)
    return Outliers(kept, removed, mean, mad)


def action_kind(term: Struct) -> str:
    """drive/turn/station keep their first argument; any other action is its functor."""
    if term.functor in ("drive", "turn", "station"):
        return f"{term.functor}({_atom(term.args[0])})"
    return term.functor


def _atom(t: Term) -> str:
    if isinstance(t, Str):
        return t.val
    return str(t)


def normalise_topic(topic: str) -> str:
    return topic.lstrip("/")


@dataclass
class MissionLog:
    """Accumulates timestamped messages of the agent's topics; `summary()` computes the statistics."""
    _t0: Optional[float] = None
    _t1: Optional[float] = None
    _seen: Dict[str, int] = field(default_factory=dict)
    _perception_times: List[float] = field(default_factory=list)
    _cycle_ms: List[float] = field(default_factory=list)
    _cycle_perceptions: List[int] = field(default_factory=list)
    _cycle_ages_ms: List[float] = field(default_factory=list)
    _bare_cycles: int = 0
    _actions: List[Tuple[float, str]] = field(default_factory=list)
    _plans: List[Tuple[float, str, str]] = field(default_factory=list)
    _milestones: List[Milestone] = field(default_factory=list)
    _phase_marks: List[Tuple[float, str]] = field(default_factory=list)
    _missions: int = 0
    _battery: List[Tuple[float, float]] = field(default_factory=list)
    _path: List[Tuple[float, float, float]] = field(default_factory=list)
    _malformed: List[Malformed] = field(default_factory=list)
    _good_lines: Set[str] = field(default_factory=set)

    def add(self, t: float, topic: str, value: Value) -> None:
        """One message of `topic` at time t (seconds): a String's text, or a number for numeric topics."""
        topic = normalise_topic(topic)
        self._stamp(t)
        self._seen[topic] = self._seen.get(topic, 0) + 1
        handler = _HANDLERS.get(topic)
        if handler is not None:
            handler(self, t, topic, value)

    def add_pose(self, t: float, x: float, y: float) -> None:
        """The robot's position in the map frame at time t."""
        self._stamp(t)
        self._path.append((t, float(x), float(y)))

    def mark_seen(self, topic: str) -> None:
        """A topic the source has (e.g. a bag connection) even if it carried no message."""
        self._seen.setdefault(normalise_topic(topic), 0)

    # -- per topic ----------------------------------------------------------------------------

    def _stamp(self, t: float) -> None:
        self._t0 = t if self._t0 is None else min(self._t0, t)
        self._t1 = t if self._t1 is None else max(self._t1, t)

    def _bad(self, t: float, topic: str, value: Value, reason: str) -> None:
        self._malformed.append(Malformed(t, topic, str(value), reason))

    def _perception(self, t: float, topic: str, value: Value) -> None:
        self._perception_times.append(t)
        text = str(value)
        if text in self._good_lines:
            return
        try:
            wire.parse_line(text)
        except wire.WireError as e:
            return self._bad(t, topic, value, str(e))
        if len(self._good_lines) < 10000:   # sensors repeat themselves: read each text once
            self._good_lines.add(text)

    def _cycle(self, t: float, topic: str, value: Value) -> None:
        """A bare cycle length in ms (older reasoners, numeric topics) or the JSON object of a newer one."""
        fields = None
        try:
            ms = float(value)
        except (TypeError, ValueError):
            fields = _json_object(value)
            if fields is None:
                return self._bad(t, topic, value, "neither a cycle length nor a JSON object")
            ms = fields.get("ms")
        if not _non_negative(ms):
            return self._bad(t, topic, value, "cycle length is not a finite non-negative number")
        if fields is None or "perceptions" not in fields:
            self._bare_cycles += 1
            self._cycle_ms.append(float(ms))
            return
        n, age = fields["perceptions"], fields.get("oldest_age_ms")
        if type(n) is not int or n < 0:
            return self._bad(t, topic, value, "perceptions is not a whole number >= 0")
        if age is not None and not _non_negative(age):
            return self._bad(t, topic, value, "oldest_age_ms is not a finite non-negative number or null")
        if n > 0 and age is None:
            return self._bad(t, topic, value, "perceptions taken but no oldest_age_ms")
        self._cycle_ms.append(float(ms))
        self._cycle_perceptions.append(n)
        if n > 0:
            self._cycle_ages_ms.append(float(age))

    def _action(self, t: float, topic: str, value: Value) -> None:
        term = self._term(t, topic, value)
        if term is None:
            return
        if term.functor in ("drive", "turn", "station") and len(term.args) != 1:
            return self._bad(t, topic, value, f"{term.functor} takes one argument")
        self._actions.append((t, action_kind(term)))

    def _term(self, t: float, topic: str, value: Value) -> Optional[Struct]:
        try:
            return wire.parse_literal(str(value))
        except wire.WireError as e:
            self._bad(t, topic, value, str(e))
            return None

    def _message(self, t: float, topic: str, value: Value) -> Optional[Struct]:
        try:
            content = parse_message(str(value)).content
        except MessageError as e:
            self._bad(t, topic, value, str(e))
            return None
        if not isinstance(content, Struct):
            self._bad(t, topic, value, "message content is not a literal")
            return None
        return content

    def _outbox(self, t: float, topic: str, value: Value) -> None:
        c = self._message(t, topic, value)
        if c is None:
            return
        first = _atom(c.args[0]) if c.args else "-"
        if c.functor == "mailUpdate":
            self._milestones.append(Milestone(t, first, tuple(_atom(a) for a in c.args[1:])))
        else:
            self._plans.append((t, c.functor, first))
        phase = _PHASE_OF.get((c.functor, first))
        if phase is not None:
            self._phase_marks.append((t, phase))

    def _inbox(self, t: float, topic: str, value: Value) -> None:
        c = self._message(t, topic, value)
        if c is not None and c.functor == "collectAndDeliverMail":
            self._missions += 1

    def _charge(self, t: float, topic: str, value: Value) -> None:
        try:
            ratio = float(value)
        except (TypeError, ValueError):
            return self._bad(t, topic, value, "charge ratio is not a number")
        if not math.isfinite(ratio):
            return self._bad(t, topic, value, "charge ratio is not finite")
        self._battery.append((t, ratio))

    # -- the statistics -----------------------------------------------------------------------

    def summary(self) -> MissionSummary:
        pt = sorted(self._perception_times)
        periods = [(b - a) * 1000.0 for a, b in zip(pt, pt[1:])]
        actions = sorted(self._actions)
        kinds = [k for _, k in actions]
        plans = Counter((g, p) for _, g, p in self._plans)
        goals = Counter(g for _, g, _ in self._plans)
        path = sorted(self._path)
        return MissionSummary(
            start=self._t0, end=self._t1,
            topics_seen=tuple(sorted(self._seen)),
            perceptions=len(pt),
            perception_periods_ms=remove_outliers(periods),
            cycles=len(self._cycle_ms),
            cycle_lengths_ms=remove_outliers(self._cycle_ms),
            perceptions_per_cycle=spread(self._cycle_perceptions),
            oldest_perception_age_ms=spread(self._cycle_ages_ms),
            cycles_without_perception_fields=self._bare_cycles,
            actions=len(kinds),
            actions_by_kind=dict(Counter(kinds).most_common()),
            plan_executions=len(self._plans),
            plan_usage=dict(plans.most_common()),
            goal_usage=dict(goals.most_common()),
            milestones=tuple(sorted(self._milestones, key=lambda m: m.t)),
            missions_requested=self._missions,
            missions_complete=sum(1 for m in self._milestones if m.what == "missionComplete"),
            deliveries=sum(1 for m in self._milestones if m.what == "delivered"),
            watchdog_overflows=plans.get(("goTo", "watchdogOverflow"), 0),
            spiral_searches=sum(1 for i, k in enumerate(kinds)
                                if k == "drive(spiral)" and (i == 0 or kinds[i - 1] != k)),
            spiral_actions=kinds.count("drive(spiral)"),
            battery_lows=goals.get("batteryLow", 0),
            phases=self._phases(),
            battery=tuple(sorted(self._battery)),
            path=tuple(path),
            distance_m=sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(path, path[1:])),
            malformed=tuple(self._malformed))

    def _phases(self) -> Tuple[Phase, ...]:
        """Consecutive phases from the start of the log to its end; the mission starts idle."""
        if self._t0 is None:
            return ()
        out: List[Phase] = []
        name, start = "idle", self._t0
        for t, new in sorted(self._phase_marks, key=lambda m: m[0]):
            if new == name:
                continue
            if t > start:
                out.append(Phase(name, start, t))
            name, start = new, t
        out.append(Phase(name, start, self._t1))
        return tuple(out)


def _json_object(value: Value) -> Optional[dict]:
    try:
        d = json.loads(str(value))
    except ValueError:
        return None
    return d if isinstance(d, dict) else None


def _non_negative(x) -> bool:
    return type(x) in (int, float) and math.isfinite(x) and x >= 0


_HANDLERS = {
    "perceptions": MissionLog._perception,
    "reasoningPerformance": MissionLog._cycle,
    "actions": MissionLog._action,
    "outbox": MissionLog._outbox,
    "inbox": MissionLog._inbox,
    "battery/charge_ratio": MissionLog._charge,
}
