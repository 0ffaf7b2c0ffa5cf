"""Golden-bag replay support: read a bag with rosbags, replay it through the pure cores, diff the results.

Used by test/test_bag_replay_tier1.py (no master) and test/test_bag_replay_tier2.py (real nodes). What
each replay compares, and why that much and no more, is written in test/bags/README.md. Messages are
read as the nodes read them: literals with jasonpy.wire, mail with jasonpy's parse_message, the
navigator's messages with its core's parsers. Nothing here imports rospy (tier 1 runs without ROS).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, Iterable, List, Optional, Sequence, Tuple

BAG_DIR = Path(__file__).resolve().parent / "bags"
REPO = Path(__file__).resolve().parents[1]
ASL = REPO / "asl" / "mailbot.asl"
MAP = REPO / "maps" / "analogue.yaml"

# Played into the chain in tier 2; the chain's own outputs are never played back into it.
SENSOR_TOPICS = ("/battery/charge_ratio", "/line_sensor/raw", "/camera/image_raw", "/inbox")


def golden_bags() -> List[Path]:
    return sorted(BAG_DIR.glob("*.bag"))


# ---------------------------------------------------------------- reading

@dataclass(frozen=True)
class Msg:
    """One recorded message: bag time (s), topic, publishing node and a plain-Python value."""
    t: float
    topic: str
    node: str
    value: object


@dataclass(frozen=True)
class Frame:
    encoding: str
    width: int
    height: int
    step: int
    data: bytes


@dataclass(frozen=True)
class Bag:
    path: Path
    start: float
    messages: Tuple[Msg, ...]

    def on(self, topic: str, node: Optional[str] = None) -> List[Msg]:
        return [m for m in self.messages if m.topic == topic and (node is None or m.node == node)]


def _plain(msgtype: str, msg) -> object:
    if msgtype in ("std_msgs/msg/String", "std_msgs/msg/Float32"):
        return msg.data if msgtype.endswith("String") else float(msg.data)
    if msgtype == "std_msgs/msg/UInt8MultiArray":
        return tuple(int(v) for v in msg.data)
    if msgtype == "sensor_msgs/msg/Image":
        return Frame(msg.encoding, int(msg.width), int(msg.height), int(msg.step), bytes(msg.data))
    if msgtype == "geometry_msgs/msg/Twist":
        return (float(msg.linear.x), float(msg.angular.z))
    if msgtype == "std_msgs/msg/Empty":
        return None
    return msg


def read_bag(path: Path, skip: Iterable[str] = ("/tf",)) -> Bag:
    """Every message of the bag in time order (rosbags' order), with its publisher's name."""
    from rosbags.rosbag1 import Reader
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS1_NOETIC)
    skip = set(skip)
    out: List[Msg] = []
    with Reader(path) as r:
        conns = [c for c in r.connections if c.topic not in skip]
        for c, t, raw in r.messages(connections=conns):
            value = _plain(c.msgtype, ts.deserialize_ros1(raw, c.msgtype))
            out.append(Msg(t / 1e9, c.topic, c.ext.callerid or "", value))
        start = r.start_time / 1e9
    return Bag(Path(path), start, tuple(out))


# ---------------------------------------------------------------- comparing

@dataclass(frozen=True)
class Item:
    """One element of a compared sequence: when it happened (bag time, s) and what it was."""
    t: float
    text: str


def collapse(items: Sequence[Item]) -> List[Item]:
    """Consecutive repeats removed (the first of each run kept, with its time)."""
    out: List[Item] = []
    for it in items:
        if not out or out[-1].text != it.text:
            out.append(it)
    return out


def first_difference(expected: Sequence[Item], actual: Sequence[Item]) -> Optional[int]:
    """Index of the first element whose text differs (or where one sequence ends early); None if equal."""
    for i, (e, a) in enumerate(zip(expected, actual)):
        if e.text != a.text:
            return i
    if len(expected) != len(actual):
        return min(len(expected), len(actual))
    return None


def _cell(items: Sequence[Item], i: int, t0: float, width: int) -> str:
    if i >= len(items):
        return "(nothing)".ljust(width)
    text = items[i].text
    if len(text) > width - 17:
        text = text[:width - 20] + "..."
    return f"#{i:<4} t={items[i].t - t0:8.3f} {text}".ljust(width)


def format_difference(what: str, expected: Sequence[Item], actual: Sequence[Item], t0: float = 0.0,
                      context: int = 3, width: int = 64, expected_name: str = "recorded",
                      actual_name: str = "replayed") -> str:
    """'' when equal; else the first differing element with its time, and `context` elements around it.

    Times are printed relative to t0 (the bag's start), so they match `rosbag play -s`.
    """
    i = first_difference(expected, actual)
    if i is None:
        return ""
    e_t = f"t={expected[i].t - t0:.3f} s" if i < len(expected) else "past its end"
    a_t = f"t={actual[i].t - t0:.3f} s" if i < len(actual) else "past its end"
    lines = [f"{what}: first difference at #{i} ({expected_name} {e_t}, {actual_name} {a_t}); "
             f"{len(expected)} {expected_name}, {len(actual)} {actual_name}",
             f"    {expected_name.ljust(width)} | {actual_name}"]
    for j in range(max(0, i - context), min(max(len(expected), len(actual)), i + context + 1)):
        mark = ">>" if j == i else "  "
        lines.append(f"  {mark}{_cell(expected, j, t0, width)} | {_cell(actual, j, t0, width).rstrip()}")
    return "\n".join(lines)


# ---------------------------------------------------------------- tier 1: the cores

def literals_of(text: str, functor: str) -> List[str]:
    """The literals with this functor in a perception message, as the agent prints them."""
    from jasonpy import wire
    return [str(lit) for lit in wire.parse_line(text) if lit.functor == functor]


def mail_update(text: str) -> Optional[str]:
    """`sender,ilf,receiver,content` of an outbox message whose content is mailUpdate(...), else None.

    Without the message id: it counts every broadcast, path-following progress included."""
    from jasonpy import Struct, parse_message
    m = parse_message(text)
    if type(m.content) is not Struct or m.content.functor != "mailUpdate":
        return None
    return f"{m.sender},{m.ilf},{m.receiver},{m.content}"


def sensor_lines_recorded(bag: Bag) -> List[Item]:
    """line(X) of each of sensor_node's perceptions."""
    return [Item(m.t, lit) for m in bag.on("/perceptions", "/sensor_node") for lit in literals_of(m.value, "line")]


def sensor_lines_derived(bag: Bag) -> List[Item]:
    """line(X) for every raw reading (the sensor node reports the newest at each tick)."""
    from mailbot_perception.line_sensor import line_literal, parse_reading
    return [Item(m.t, line_literal(parse_reading(m.value))) for m in bag.on("/line_sensor/raw")]


def post_points_recorded(bag: Bag) -> List[Item]:
    return [Item(m.t, m.value) for m in bag.on("/postPoint")]


def decoded_codes(bag: Bag) -> List[Item]:
    """The code each camera frame shows ('' for none), decoded by the sensor node's decoder."""
    from mailbot_perception.qr_camera import QrDecoder, frame_from_image
    decoder = QrDecoder()
    seen: Dict[bytes, str] = {}   # a frame identical to an earlier one decodes the same (plain floor)
    out = []
    for m in bag.on("/camera/image_raw"):
        f = m.value
        if f.data not in seen:
            grey = frame_from_image(f.encoding, f.width, f.height, f.step, f.data, None)
            seen[f.data] = decoder.decode(grey).text or ""
        out.append(Item(m.t, seen[f.data]))
    return out


def post_points_derived(codes: Sequence[Item], map_path: Path = MAP) -> List[Item]:
    """postPoint(C,P) for each frame with a code of the map, through the sensor node's tracker."""
    from mailbot_perception.maps import load_map
    from mailbot_perception.post_tracker import PostTracker
    tracker = PostTracker(load_map(str(map_path)))
    out = []
    for c in codes:
        point = tracker.see(c.text) if c.text else None
        if point is not None:
            out.append(Item(c.t, point.literal))
    return out


def battery_recorded(bag: Bag) -> List[Item]:
    return [Item(m.t, m.value) for m in bag.on("/perceptions", "/battery_translator")]


def battery_derived(bag: Bag) -> List[Item]:
    from mailbot_perception.battery import battery_literals
    return [Item(m.t, " ".join(battery_literals(m.value))) for m in bag.on("/battery/charge_ratio")]


def directions_recorded(bag: Bag) -> List[Item]:
    return [Item(m.t, m.value) for m in bag.on("/perceptions", "/navigator")]


def directions_derived(bag: Bag, map_path: Path = MAP, race: float = 0.1) -> List[Item]:
    """The navigator core's answer to each recorded postPoint, destinations set as recorded.

    A setDestination and a postPoint published within `race` s of each other may reach the navigator
    in either order, whatever order the recorder saw: for such a post point both answers are right,
    and the item is the set of both (`Item.text` the one the navigator would give first).
    """
    from mailbot_perception.maps import load_map
    from mailbot_perception.navigation import Navigator, parse_destination, parse_post_point
    nav = Navigator(load_map(str(map_path)))
    out = []
    msgs = bag.messages
    for i, m in enumerate(msgs):
        if m.topic == "/setDestination":
            nav.set_destination(parse_destination(m.value))
        elif m.topic == "/postPoint":
            here = parse_post_point(m.value)
            answer = nav.direction(*here).literal
            soon = next((n for n in msgs[i + 1:] if n.t - m.t <= race and n.topic == "/setDestination"), None)
            if soon is not None:
                ahead = Navigator(nav.map)
                ahead.set_destination(parse_destination(soon.value))
                answer = Alternatives(answer, ahead.direction(*here).literal)
            out.append(Item(m.t, answer))
    return out


class Alternatives(str):
    """A derived text for which a second text is right too (a race the recording cannot settle)."""

    def __new__(cls, text: str, other: str):
        obj = super().__new__(cls, text)
        obj.other = other
        return obj

    def __eq__(self, other) -> bool:
        return str.__eq__(self, other) or other == self.other

    def __ne__(self, other) -> bool:
        return not self.__eq__(other)

    __hash__ = str.__hash__


def close_velocities(recorded: Sequence[Item], derived: Sequence[Item], angular_tol: float = 0.03) -> List[Item]:
    """`derived` with each cmd_vel that is within `angular_tol` rad/s of the recorded one at its index
    replaced by the recorded text: the spiral's turn rate follows the search time, so the node and the
    core, ticking a few ms apart, differ in the second decimal. Other differences stay."""
    out = list(derived)
    for i, (r, d) in enumerate(zip(recorded, derived)):
        if r.text.startswith("cmd_vel(") and d.text.startswith("cmd_vel(") and r.text != d.text:
            (rl, ra), (dl, da) = (velocity_of(x.text) for x in (r, d))
            if abs(rl - dl) < 0.005 and abs(ra - da) <= angular_tol:
                out[i] = Item(d.t, r.text)
    return out


@dataclass(frozen=True)
class Cycle:
    t: float
    number: int
    percepts: Tuple[str, ...]
    mail: Tuple[str, ...]
    actions: Tuple[str, ...]
    sent: Tuple[str, ...]
    arrived: int = 1   # 0: a cycle that took no perception (keep-up), hence no belief update

    def outcome(self) -> str:
        return f"cycle {self.number}: actions {list(self.actions)} sent {list(self.sent)}"


def cycles_recorded(bag: Bag) -> List[Cycle]:
    out = []
    for m in bag.on("/reasoner/cycles"):
        d = json.loads(m.value)
        out.append(Cycle(m.t, d["cycle"], tuple(d["percepts"]), tuple(d["mail"]), tuple(d["actions"]),
                         tuple(d["sent"]), d.get("arrived", 1)))
    return out


def cycles_replayed(recorded: Sequence[Cycle], asl: Path = ASL) -> List[Cycle]:
    """A fresh agent run on the recorded cycles' percepts and mail, one reasoning cycle each.

    The numbering follows the recording's (the bag may start after the reasoner's first cycles; before
    the mission the agent has nothing but its percepts, so a fresh agent is in the same state).
    """
    from mailbot_agent.savi import PerceptionQueue, SaviLoop, build_agent
    agent = build_agent(str(asl), "0", ["user"], lambda a: None, lambda m: None)
    loop = SaviLoop(agent, PerceptionQueue())
    out = []
    for c in recorded:
        for text in c.mail:
            agent.arch.inbox.put(text)
        r = loop.cycle(list(c.percepts) if c.arrived else None)
        out.append(Cycle(c.t, c.number, r.percepts, r.mail, r.actions, r.sent))
    return out


def velocity_text(linear: float, angular: float) -> str:
    return f"cmd_vel({linear:+.2f},{angular:+.2f})"


def velocity_of(text: str) -> Tuple[float, float]:
    """(linear, angular) back from velocity_text's `cmd_vel(+0.20,-0.50)`."""
    from jasonpy import wire
    lit = wire.parse_literal(text)
    return tuple(a.val for a in lit.args)


def commands_recorded(bag: Bag) -> List[Item]:
    """cmd_vel, setDestination, dock and undock as the action translator published them."""
    out = []
    for m in bag.messages:
        if m.topic == "/cmd_vel":
            out.append(Item(m.t, velocity_text(*m.value)))
        elif m.topic == "/setDestination" and m.node == "/action_translator":
            out.append(Item(m.t, f"setDestination({m.value})"))
        elif m.topic in ("/dock", "/undock"):
            out.append(Item(m.t, m.topic.lstrip("/")))
    return out


def commands_derived(bag: Bag, rate: float = 20.0) -> List[Item]:
    """The translator core fed the recorded actions and line perceptions, ticked at the node's rate.

    Bag time stands for the node's clock (the bags are recorded at rate_factor 1).
    """
    from mailbot_actions.translation import Dock, SetDestination, Translator, Undock, Velocity
    tr = Translator()
    out: List[Item] = []

    def emit(t: float, commands) -> None:
        for c in commands:
            if isinstance(c, Velocity):
                out.append(Item(t, velocity_text(c.linear, c.angular)))
            elif isinstance(c, SetDestination):
                out.append(Item(t, f"setDestination({c.post})"))
            elif isinstance(c, Dock):
                out.append(Item(t, "dock"))
            elif isinstance(c, Undock):
                out.append(Item(t, "undock"))

    events = [m for m in bag.messages if m.topic == "/actions"
              or (m.topic == "/perceptions" and literals_of(m.value, "line"))]
    if not events:
        return out
    period = 1.0 / rate
    next_tick = events[0].t
    for m in events:
        while next_tick <= m.t:
            emit(next_tick, tr.tick(next_tick))
            next_tick += period
        if m.topic == "/actions":
            emit(m.t, tr.on_action(m.value, m.t))
        else:
            emit(m.t, tr.on_perceptions(m.value, m.t))
    end = bag.messages[-1].t
    while next_tick <= end:
        emit(next_tick, tr.tick(next_tick))
        next_tick += period
    return out


# ---------------------------------------------------------------- actions (both tiers)

def actions_of(msgs: Sequence[Msg]) -> List[Item]:
    return [Item(m.t, m.value) for m in msgs]


def milestones(actions: Sequence[Item]) -> List[Item]:
    """The actions that are not path following: setDestination, turn and station, in order."""
    return [a for a in actions if not a.text.startswith("drive(")]


def drive_runs(actions: Sequence[Item]) -> List[Item]:
    """The action sequence with consecutive repeats collapsed."""
    return collapse(actions)


def unexplained(outputs: Sequence[Item], inputs: Sequence[Item], window: float,
                explain: Callable[[str], str] = lambda s: s) -> List[str]:
    """Each output that no input of the `window` seconds before it (or at its time) explains."""
    bad, j, recent = [], 0, []
    for o in outputs:
        while j < len(inputs) and inputs[j].t <= o.t + 1e-6:
            recent.append(inputs[j])
            j += 1
        if not any(explain(i.text) == o.text for i in recent if i.t >= o.t - window - 1e-6):
            bad.append(f"t={o.t:.3f} {o.text}")
    return bad


def runs(items: Sequence[Item], end: float) -> List[Tuple[str, float, float]]:
    """(text, start, duration) of each run of equal consecutive items; the last run lasts until `end`."""
    c = collapse(items)
    return [(it.text, it.t, (c[k + 1].t if k + 1 < len(c) else end) - it.t) for k, it in enumerate(c)]


def missed_only_short_states(recorded: Sequence[str], derived_runs: Sequence[Tuple[str, float, float]],
                             shortest: float) -> bool:
    """Whether `recorded` (collapsed) is `derived_runs` with only runs shorter than `shortest` s dropped.

    A sampler at 10 Hz may miss a state of the 20 Hz sensor that lasted one sample; it cannot miss a
    longer one, nor report a state the sensor never read.
    """
    from functools import lru_cache

    @lru_cache(maxsize=None)
    def ok(i: int, j: int, last: Optional[str]) -> bool:
        # i: next recorded item, j: next derived run, last: the last state kept
        if j == len(derived_runs):
            return i == len(recorded)
        text, _, dur = derived_runs[j]
        if text == last:                       # merges with the previous kept run
            return ok(i, j + 1, last)
        if i < len(recorded) and recorded[i] == text and ok(i + 1, j + 1, text):
            return True
        return dur < shortest and ok(i, j + 1, last)

    import sys
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 4 * len(derived_runs) + 100))
    return ok(0, 0, None)


def align_ends(expected: Sequence[Item], actual: Sequence[Item], max_head: int = 5,
               max_lag: Optional[float] = None) -> Tuple[List[Item], List[Item], int]:
    """Both sequences with the longer one's first messages dropped so that their ends line up.

    At start-up the recorder connects to each publisher at its own moment, so it may hold a few
    outputs of inputs it missed, or inputs whose outputs it missed. At most `max_head` are dropped;
    a larger difference is left for the comparison to show. With `max_lag`, items compared must also
    lie within that many seconds of each other (an item's text is suffixed with its lag otherwise).
    """
    k = len(expected) - len(actual)
    if abs(k) > max_head:
        k = 0
    e = list(expected[k:]) if k > 0 else list(expected)
    a = list(actual[-k:]) if k < 0 else list(actual)
    if max_lag is not None:
        a = [Item(y.t, y.text if abs(y.t - x.t) <= max_lag else f"{y.text} (at {y.t - x.t:+.3f} s from the recorded)")
             for x, y in zip(e, a)] + a[len(e):]
    return e, a, k


def check(what: str, expected: Sequence[Item], actual: Sequence[Item], t0: float,
          failures: List[str], **kw) -> None:
    """Append the readable difference to `failures` (nothing when equal)."""
    diff = format_difference(what, expected, actual, t0, **kw)
    if diff:
        failures.append(diff)


Checker = Callable[[Bag, List[str]], None]
__all__ = ["Bag", "Msg", "Item", "read_bag", "golden_bags", "collapse", "first_difference", "format_difference",
           "check", "milestones", "drive_runs", "actions_of"]
