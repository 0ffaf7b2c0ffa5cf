"""The paper's evaluation (section 6.4, Figures 7-10) from a rosbag: PNG figures and a Markdown summary.

    rosrun mailbot_report report BAG [-o DIR] [--map maps/analogue.yaml]
    python3 -m mailbot_report.report BAG [-o DIR]

Reads the bag with `rosbags` (no ROS master, no rospy), feeds the agent's topics to
`mission_log.MissionLog`, and writes into DIR (default: BAG's name + `_report`, beside the bag):
fig7_perception_period.png, fig8_cycle_length.png, fig9_plan_usage.png, fig10_action_usage.png,
path.png (robot path over the map), battery_timeline.png (charge ratio and mission phases), and
summary.md, which starts with `key: value` lines. A figure whose topic is not in the bag is not
drawn, and the summary names what is missing.

The robot's path is the tf chain map -> ... -> base_footprint (composed from /tf, e.g. the
simulator's map -> odom and create_driver's odom -> base_footprint), else nav_msgs/Odometry `odom`.
"""
from __future__ import annotations

import argparse
import math
import sys
import textwrap
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from .mission_log import AGENT_TOPICS, PHASES, MissionLog, MissionSummary, Spread, normalise_topic

POSE_TOPICS = ("tf", "tf_static", "odom")
FIGURES = {  # file name -> (what it shows, the topics it needs)
    "fig7_perception_period.png": ("Figure 7: perception period", ("perceptions",)),
    "fig8_cycle_length.png": ("Figure 8: reasoning-cycle length", ("reasoningPerformance",)),
    "fig9_plan_usage.png": ("Figure 9: plan executions by goal and plan", ("outbox",)),
    "fig10_action_usage.png": ("Figure 10: actions by kind", ("actions",)),
    "path.png": ("robot path over the map", ("tf or odom",)),
    "battery_timeline.png": ("battery level and mission phases", ("battery/charge_ratio or outbox",)),
}

Transform2D = Tuple[float, float, float]  # x, y, yaw


def _compose(a: Transform2D, b: Transform2D) -> Transform2D:
    x, y, th = a
    c, s = math.cos(th), math.sin(th)
    return (x + c * b[0] - s * b[1], y + s * b[0] + c * b[1], th + b[2])


def _yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


@dataclass
class PoseTracker:
    """Latest transform of every child frame; resolves base_frame in map_frame through any chain."""
    map_frame: str = "map"
    base_frame: str = "base_footprint"
    parent_of: Dict[str, Tuple[str, Transform2D]] = field(default_factory=dict)

    def update(self, parent: str, child: str, tf: Transform2D) -> None:
        self.parent_of[child.lstrip("/")] = (parent.lstrip("/"), tf)

    def pose(self) -> Optional[Transform2D]:
        frame, chain = self.base_frame, []
        for _ in range(len(self.parent_of) + 1):
            if frame == self.map_frame:
                out = (0.0, 0.0, 0.0)
                for tf in reversed(chain):
                    out = _compose(out, tf)
                return out
            if frame not in self.parent_of:
                return None
            frame, tf = self.parent_of[frame]
            chain.append(tf)
        return None  # a loop in the tree


@dataclass
class BagContents:
    log: MissionLog                  # times in seconds since the start of the bag
    start_ns: int                    # the bag's start time (ns since the epoch)
    topics: Tuple[str, ...]          # every topic in the bag, without leading slash
    path_source: Optional[str]       # "tf", "odom" or None
    errors: List[str] = field(default_factory=list)


def read_bag(path, map_frame: str = "map", base_frame: str = "base_footprint",
             log: Optional[MissionLog] = None) -> BagContents:
    """Every agent topic, battery and pose message of the bag, in time order, into a MissionLog."""
    from rosbags.rosbag1 import Reader
    from rosbags.typesys import Stores, get_typestore, get_types_from_msg

    log = log if log is not None else MissionLog()
    ts = get_typestore(Stores.ROS1_NOETIC)
    tracker = PoseTracker(map_frame, base_frame)
    tf_poses: List[Tuple[float, float, float]] = []
    odom_poses: List[Tuple[float, float, float]] = []
    errors: List[str] = []
    with Reader(str(path)) as reader:
        unknown = {}
        for c in reader.connections:
            if c.msgtype not in ts.types:
                unknown.update(get_types_from_msg(c.msgdef.data, c.msgtype))
        if unknown:
            ts.register(unknown)
        topics = tuple(sorted({normalise_topic(c.topic) for c in reader.connections}))
        wanted = [c for c in reader.connections
                  if normalise_topic(c.topic) in AGENT_TOPICS + POSE_TOPICS]
        for topic in topics:
            if topic in AGENT_TOPICS:
                log.mark_seen(topic)
        start_ns = reader.start_time
        for conn, t_ns, raw in reader.messages(connections=wanted):
            t = (t_ns - start_ns) * 1e-9  # relative, so float seconds keep nanosecond precision
            topic = normalise_topic(conn.topic)
            try:
                msg = ts.deserialize_ros1(raw, conn.msgtype)
            except Exception as e:  # a truncated or mistyped record must not end the report
                errors.append(f"{path}: {topic} at {t:.3f}: cannot deserialize {conn.msgtype}: {e}")
                continue
            if topic in AGENT_TOPICS:
                if hasattr(msg, "data"):
                    log.add(t, topic, msg.data)
                else:
                    errors.append(f"{path}: {topic} has type {conn.msgtype}, expected one with 'data'")
            elif topic in ("tf", "tf_static") and hasattr(msg, "transforms"):
                for tr in msg.transforms:
                    v, q = tr.transform.translation, tr.transform.rotation
                    tracker.update(tr.header.frame_id, tr.child_frame_id, (v.x, v.y, _yaw(q)))
                pose = tracker.pose()
                if pose is not None:
                    tf_poses.append((t, pose[0], pose[1]))
            elif topic == "odom" and hasattr(msg, "pose"):
                p = msg.pose.pose.position
                odom_poses.append((t, p.x, p.y))
    poses, source = (tf_poses, "tf") if tf_poses else (odom_poses, "odom") if odom_poses else ([], None)
    for t, x, y in poses:
        log.add_pose(t, x, y)
    return BagContents(log, start_ns, topics, source, errors)


# ---- figures -------------------------------------------------------------------------------------

def _figure(width: float = 6.4, height: float = 4.0):
    from matplotlib.figure import Figure
    return Figure(figsize=(width, height), dpi=100, layout="tight")


def _histogram(values: Sequence[float], title: str, xlabel: str, out: Path, removed: int,
               caption: str = "") -> Path:
    fig = _figure(height=4.6 if caption else 4.0)
    ax = fig.add_subplot()
    ax.hist(values, bins=min(40, max(5, int(math.sqrt(len(values))) + 1)), color="tab:blue",
            edgecolor="white")
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("count")
    ax.text(0.98, 0.95, f"n = {len(values)}, outliers removed = {removed}", ha="right", va="top",
            transform=ax.transAxes, fontsize=8)
    if caption:
        fig.supxlabel(textwrap.fill(caption, 110), fontsize=7)
    fig.savefig(out)
    return out


def _shares(counts: Dict[str, int], title: str, out: Path) -> Path:
    total = sum(counts.values())
    labels = list(counts)[::-1]
    shares = [100.0 * counts[k] / total for k in labels]
    fig = _figure(7.0, max(2.5, 0.3 * len(labels) + 1.2))
    ax = fig.add_subplot()
    ax.barh(labels, shares, color="tab:green")
    for i, (k, v) in enumerate(zip(labels, shares)):
        ax.text(v, i, f" {v:.1f}% ({counts[k]})", va="center", fontsize=7)
    ax.set_xlim(0, max(shares) * 1.25)
    ax.set_xlabel(f"share (%) of {total}")
    ax.set_title(title)
    ax.tick_params(axis="y", labelsize=7)
    fig.savefig(out)
    return out


def fig_perception_period(s: MissionSummary, out: Path) -> Optional[Path]:
    p = s.perception_periods_ms
    if not p.kept:
        return None
    return _histogram(p.kept, "Perception period", "time between perceptions messages (ms)", out,
                      len(p.removed))


def fig_cycle_length(s: MissionSummary, out: Path) -> Optional[Path]:
    c = s.cycle_lengths_ms
    if not c.kept:
        return None
    return _histogram(c.kept, "Reasoning-cycle length", "cycle length (ms)", out, len(c.removed),
                      cycle_caption(s))


def _spread_text(x: Spread, unit: str = "") -> str:
    return f"p50 {x.p50:.4g}{unit}, p99 {x.p99:.4g}{unit}, max {x.max:.4g}{unit}"


def kept_up_text(s: MissionSummary) -> str:
    """Whether the agent kept up with its perceptions, from what the cycles took and how long it waited."""
    if not s.perception_fields_recorded:
        return ("perception messages per cycle and their wait not recorded (this bag's "
                "reasoningPerformance carries only the cycle length)")
    per, age = s.perceptions_per_cycle, s.oldest_perception_age_ms
    text = f"perception messages per cycle: mean {per.mean:.3g}, {_spread_text(per)}"
    if age.n:
        text += f"; oldest perception's age at cycle start: {_spread_text(age, ' ms')}"
    return text


def cycle_caption(s: MissionSummary) -> str:
    """Figure 8's caption: the cycle lengths beside what says whether the agent kept up."""
    return f"{s.cycles} cycles; {kept_up_text(s)}."


def fig_plan_usage(s: MissionSummary, out: Path) -> Optional[Path]:
    if not s.plan_usage:
        return None
    return _shares({f"!{g} ({p})": n for (g, p), n in s.plan_usage.items()},
                   "Plan executions by goal (plan)", out)


def fig_action_usage(s: MissionSummary, out: Path) -> Optional[Path]:
    if not s.actions_by_kind:
        return None
    return _shares(s.actions_by_kind, "Actions by kind", out)


def fig_path(s: MissionSummary, the_map, out: Path) -> Optional[Path]:
    if not s.path:
        return None
    fig = _figure(6.0, 6.0)
    ax = fig.add_subplot()
    if the_map is not None:
        for e in the_map.edges:
            xs, ys = zip(*e.tape)
            ax.plot(xs, ys, color="0.75", linewidth=6, solid_capstyle="round", zorder=1)
        for p in the_map.posts.values():
            dock = p.name in the_map.docks
            ax.scatter([p.x], [p.y], s=80, marker="s" if dock else "o",
                       color="tab:orange" if dock else "tab:red", zorder=3)
            ax.annotate(p.name + (" (dock)" if dock else ""), (p.x, p.y), textcoords="offset points",
                        xytext=(6, 6), fontsize=8)
    xs = [x for _, x, _ in s.path]
    ys = [y for _, _, y in s.path]
    ax.plot(xs, ys, color="tab:blue", linewidth=1.2, zorder=2, label=f"path ({s.distance_m:.2f} m)")
    ax.scatter([xs[0]], [ys[0]], marker="^", color="tab:green", zorder=4, label="start")
    ax.scatter([xs[-1]], [ys[-1]], marker="x", color="black", zorder=4, label="end")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Robot path" + (f" on {the_map.name}" if the_map is not None else ""))
    ax.legend(fontsize=8, loc="best")
    fig.savefig(out)
    return out


_PHASE_COLOURS = dict(zip(PHASES, ("0.9", "tab:cyan", "tab:purple", "tab:red", "tab:orange",
                                   "tab:olive")))


def fig_battery_timeline(s: MissionSummary, out: Path) -> Optional[Path]:
    has_phases = any(p.name != "idle" for p in s.phases) or bool(s.milestones)
    if not s.battery and not has_phases:
        return None
    t0 = s.start
    fig = _figure(8.0, 3.8)
    ax = fig.add_subplot()
    seen = set()
    for p in s.phases:
        label = p.name if p.name not in seen else None
        seen.add(p.name)
        ax.axvspan(p.start - t0, p.end - t0, color=_PHASE_COLOURS.get(p.name, "0.8"), alpha=0.3,
                   label=label, linewidth=0)
    for m in s.milestones:
        ax.axvline(m.t - t0, color="0.3", linestyle=":", linewidth=0.8)
        ax.text(m.t - t0, 1.02, m.what, rotation=90, fontsize=6, va="bottom", ha="center",
                transform=ax.get_xaxis_transform())
    if s.battery:
        ax.plot([t - t0 for t, _ in s.battery], [r for _, r in s.battery], color="black",
                linewidth=1.2, label="charge ratio")
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("time since the start of the bag (s)")
    ax.set_ylabel("battery charge ratio")
    ax.set_title("Battery and mission phases" + ("" if s.battery else " (no battery topic)"),
                 pad=40)
    ax.legend(fontsize=7, loc="lower left", ncol=4)
    fig.savefig(out)
    return out


# ---- summary -------------------------------------------------------------------------------------

def _num(v: Optional[float]) -> str:
    return "none" if v is None else f"{v:.6g}"


def _n(count: int, word: str) -> str:
    return f"{count} {word}" + ("" if count == 1 else "s")


def _pct(n: int, total: int) -> str:
    return f"{100.0 * n / total:.1f}%" if total else "-"


def key_values(s: MissionSummary, missing: Sequence[str], figures: Sequence[str]) -> List[Tuple[str, str]]:
    p, c = s.perception_periods_ms, s.cycle_lengths_ms
    top_plan = next(iter(s.plan_usage), None)
    top_action = next(iter(s.actions_by_kind), None)
    per, age = s.perceptions_per_cycle, s.oldest_perception_age_ms
    return [
        ("perception_period_median_ms", _num(p.median)),
        ("cycle_length_median_ms", _num(c.median)),
        ("cycles", str(s.cycles)),
        ("actions", str(s.actions)),
        ("delivered", "true" if s.delivered else "false"),
        ("watchdog_overflows", str(s.watchdog_overflows)),
        ("spiral_searches", str(s.spiral_searches)),
        ("spiral_actions", str(s.spiral_actions)),
        ("perceptions", str(s.perceptions)),
        ("perception_outliers_removed", str(len(p.removed))),
        ("cycle_outliers_removed", str(len(c.removed))),
        ("cycle_length_min_ms", _num(min(c.kept) if c.kept else None)),
        ("cycle_length_max_ms", _num(max(c.kept) if c.kept else None)),
        ("perception_messages_per_cycle_mean", _num(per.mean)),
        ("perception_messages_per_cycle_p50", _num(per.p50)),
        ("perception_messages_per_cycle_p99", _num(per.p99)),
        ("perception_messages_per_cycle_max", _num(per.max)),
        ("oldest_perception_age_ms_p50", _num(age.p50)),
        ("oldest_perception_age_ms_p99", _num(age.p99)),
        ("oldest_perception_age_ms_max", _num(age.max)),
        ("cycles_without_perception_fields", str(s.cycles_without_perception_fields)),
        ("plan_executions", str(s.plan_executions)),
        ("top_plan", "none" if top_plan is None else f"{top_plan[0]}({top_plan[1]})"),
        ("top_action", top_action or "none"),
        ("missions_requested", str(s.missions_requested)),
        ("missions_complete", str(s.missions_complete)),
        ("deliveries", str(s.deliveries)),
        ("battery_lows", str(s.battery_lows)),
        ("distance_m", f"{s.distance_m:.3f}" if s.path else "none"),
        ("duration_s", f"{s.duration_s:.3f}"),
        ("malformed", str(len(s.malformed))),
        ("missing_topics", ",".join(missing) if missing else "none"),
        ("figures", ",".join(figures) if figures else "none"),
    ]


def parse_key_values(text: str) -> Dict[str, str]:
    """The leading `key: value` lines of a summary.md (up to the first blank line)."""
    out = {}
    for line in text.splitlines():
        if not line.strip():
            break
        key, _, value = line.partition(": ")
        out[key] = value
    return out


def observations(s: MissionSummary) -> List[str]:
    """The paper's section 6.4 observations, measured on this bag."""
    lines: List[str] = []
    p, c = s.perception_periods_ms, s.cycle_lengths_ms
    lines.append("## Reasoning performance (Figures 7 and 8)\n")
    if p.median is not None:
        lines.append(f"- Perceptions were published every {p.median:.4g} ms (median of {len(p.kept)} "
                     f"periods; {_n(len(p.removed), 'outlier')} removed).")
    else:
        lines.append("- Perception period: not measurable (fewer than two `perceptions` messages).")
    if c.median is not None:
        lo, hi = min(c.kept), max(c.kept)
        lines.append(f"- Reasoning cycles took {c.median:.4g} ms (median of {len(c.kept)} cycles; "
                     f"{_n(len(c.removed), 'outlier')} removed), between {lo:.4g} and {hi:.4g} ms: "
                     f"a {hi - lo:.4g} ms range (the paper: 100-106 ms, a 6 ms range).")
    else:
        lines.append("- Reasoning-cycle length: not measurable (no `reasoningPerformance` messages).")
    lines.append(f"- {_observe_kept_up(s)}")
    if s.missions_requested or s.deliveries:
        done = "was delivered" if s.delivered else "was not delivered"
        lines.append(f"- Missions requested: {s.missions_requested}; the mail {done} "
                     f"({_n(s.deliveries, 'delivery').replace('ys', 'ies')}, "
                     f"{_n(s.missions_complete, 'mission')} complete).")
    lines.append("\n## Plan and action frequency (Figures 9 and 10)\n")
    if s.plan_usage:
        top = list(s.plan_usage.items())[:5]
        lines.append("- Most used plans: " + ", ".join(
            f"!{g}({pl}) {_pct(n, s.plan_executions)}" for (g, pl), n in top) + ".")
        lines.append("- By goal: " + ", ".join(
            f"!{g} {_pct(n, s.plan_executions)}" for g, n in s.goal_usage.items()) + ".")
        defaults = {g: n for (g, pl), n in s.plan_usage.items() if pl == "default"}
        lines.append("- Default plans ran " + (", ".join(f"!{g} {n}x" for g, n in defaults.items())
                                                 if defaults else "never") + ".")
    else:
        lines.append("- No plan executions (no `outbox` progress messages).")
    lines.append(f"- The watchdog overflow plan of !goTo fired {_n(s.watchdog_overflows, 'time')}.")
    if s.actions_by_kind:
        lines.append("- Most used actions: " + ", ".join(
            f"{k} {_pct(n, s.actions)}" for k, n in list(s.actions_by_kind.items())[:5]) + ".")
        turns = sum(n for k, n in s.actions_by_kind.items() if k.startswith("turn("))
        lines.append(f"- setDestination: {s.actions_by_kind.get('setDestination', 0)}; turns: {turns} "
                     f"({_pct(turns, s.actions)}).")
    lines.append(f"- Spiral search (line lost): {_n(s.spiral_searches, 'search').replace('chs', 'ches')}, "
                 f"{s.spiral_actions} drive(spiral) actions ({_pct(s.spiral_actions, s.actions)} of the actions).")
    if s.battery_lows:
        lines.append(f"- Battery low fired {_n(s.battery_lows, 'time')}.")
    return lines


def _observe_kept_up(s: MissionSummary) -> str:
    if s.cycles and not s.perception_fields_recorded:
        return ("Whether the reasoner kept up is not known from this bag: its `reasoningPerformance` "
                "messages carry only the cycle length (a reasoner from before the perception fields), "
                "not how many perception messages each cycle took nor how long they had waited.")
    if not s.perception_fields_recorded:
        return "Whether the reasoner kept up: not measurable (no reasoning cycles)."
    per, age = s.perceptions_per_cycle, s.oldest_perception_age_ms
    text = f"Each cycle took {per.mean:.3g} perception messages on average ({_spread_text(per)})"
    if not age.n:
        return text + ", so no perception ever waited for a cycle."
    text += f"; the oldest had waited {_spread_text(age, ' ms')} when its cycle started"
    period = s.perception_period_median_ms
    if period is None:
        return text + "."
    # The median says how the reasoner usually did, the p99 whether it fell behind now and then.
    if age.p50 >= period:
        return (text + f": the median wait is as long as the median perception period ({period:.4g} ms) or "
                "longer, so perceptions queued between cycles, as the paper observed.")
    text += (f": the median wait is under the median perception period ({period:.4g} ms), so the reasoner "
             "kept up")
    if age.p99 >= period:
        return text + ", though in 1% of the cycles a message had waited a whole period or more."
    return text + ", and even the p99 wait is under one period."


def write_report(bag, out_dir=None, map_path=None, map_frame: str = "map",
                 base_frame: str = "base_footprint") -> Tuple[MissionSummary, Dict[str, Path], Path]:
    """Figures and summary.md for one bag; returns (summary, figure name -> path, summary path)."""
    bag = Path(bag)
    out = Path(out_dir) if out_dir else bag.with_name(bag.stem + "_report")
    out.mkdir(parents=True, exist_ok=True)
    contents = read_bag(bag, map_frame, base_frame)
    s = contents.log.summary()
    notes = list(contents.errors)
    the_map = None
    if s.path:
        from mailbot_perception.maps import MapError, default_map_path, load_map
        try:
            the_map = load_map(map_path or default_map_path())
        except MapError as e:
            notes.append(f"map not drawn: {e}")
    makers = {
        "fig7_perception_period.png": lambda p: fig_perception_period(s, p),
        "fig8_cycle_length.png": lambda p: fig_cycle_length(s, p),
        "fig9_plan_usage.png": lambda p: fig_plan_usage(s, p),
        "fig10_action_usage.png": lambda p: fig_action_usage(s, p),
        "path.png": lambda p: fig_path(s, the_map, p),
        "battery_timeline.png": lambda p: fig_battery_timeline(s, p),
    }
    figures: Dict[str, Path] = {}
    for name, make in makers.items():
        target = out / name
        if target.exists():
            target.unlink()  # a figure this bag cannot give must not survive from an earlier run
        made = make(target)
        if made is not None:
            figures[name] = made
    missing = s.missing()
    if contents.path_source is None:
        missing.append("tf/odom")
    path = out / "summary.md"
    path.write_text(_markdown(bag, s, contents, missing, figures, notes))
    return s, figures, path


def _markdown(bag: Path, s: MissionSummary, contents: BagContents, missing: Sequence[str],
              figures: Dict[str, Path], notes: Sequence[str]) -> str:
    lines = [f"{k}: {v}" for k, v in key_values(s, missing, list(figures))]
    lines += ["", f"# Mission report: {bag.name}", "",
              f"{s.duration_s:.1f} s of bag, {s.perceptions} perceptions, {s.cycles} reasoning cycles, "
              f"{s.actions} actions, {s.plan_executions} plan executions."
              + (f" Path from {contents.path_source}: {s.distance_m:.2f} m." if s.path else ""), ""]
    lines += observations(s)
    lines += ["", "## Figures", ""]
    for name, (what, needs) in FIGURES.items():
        if name in figures:
            lines.append(f"- {what}: ![{what}]({name})")
            if name == "fig8_cycle_length.png":
                lines.append(f"  {cycle_caption(s)}")
        else:
            lines.append(f"- {what}: not drawn (needs {', '.join(needs)}: no data in the bag)")
    if s.phases:
        lines += ["", "## Mission phases", "", "| phase | from (s) | to (s) |", "|---|---|---|"]
        lines += [f"| {p.name} | {p.start - s.start:.2f} | {p.end - s.start:.2f} |" for p in s.phases]
    if missing:
        lines += ["", "## Missing", "", "Topics not in the bag: " + ", ".join(f"`{m}`" for m in missing)
                  + "."]
    if s.malformed:
        lines += ["", f"## Malformed messages ({len(s.malformed)})", ""]
        lines += [f"- {m.topic} at {m.t - s.start:.3f} s: `{m.text}`: {m.reason}" for m in s.malformed[:50]]
    if notes:
        lines += ["", "## Notes", ""] + [f"- {n}" for n in notes]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="report", description=__doc__.split("\n")[0])
    ap.add_argument("bag", help="a rosbag with the agent's topics")
    ap.add_argument("-o", "--out", help="output directory (default: BAG's name + _report)")
    ap.add_argument("--map", help="map YAML for the post points (default: maps/analogue.yaml)")
    ap.add_argument("--map-frame", default="map")
    ap.add_argument("--base-frame", default="base_footprint")
    a = ap.parse_args(argv)
    if not Path(a.bag).is_file():
        print(f"report: {a.bag}: no such bag file", file=sys.stderr)
        return 2
    from rosbags.rosbag1 import ReaderError
    try:
        s, figures, summary = write_report(a.bag, a.out, a.map, a.map_frame, a.base_frame)
    except (ReaderError, OSError) as e:
        print(f"report: {a.bag}: cannot read the bag: {e}", file=sys.stderr)
        return 1
    print(summary)
    for p in figures.values():
        print(p)
    for m in s.missing():
        print(f"report: {a.bag}: no {m} topic", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
