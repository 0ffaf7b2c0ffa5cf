"""Tests of the bag report: bags written here with rosbags, figures' numbers, PNGs, missing topics, the CLI."""
import json
import math
import subprocess

import pytest
from PIL import Image
from rosbags.rosbag1 import Writer
from rosbags.typesys import Stores, get_typestore, get_types_from_msg

from mailbot_report.report import PoseTracker, main, parse_key_values, write_report

TS = get_typestore(Stores.ROS1_NOETIC)
if "tf2_msgs/msg/TFMessage" not in TS.types:  # not in rosbags' noetic store; tf2_msgs/TFMessage.msg
    TS.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
T0_NS = 1_700_000_000 * 10**9   # a real epoch: times are stored and read in integer ns
T0 = 0.0
FIGS = ("fig7_perception_period.png", "fig8_cycle_length.png", "fig9_plan_usage.png",
        "fig10_action_usage.png", "path.png", "battery_timeline.png")

# The bag's planted content, and what the report must say about it.
PERIOD_S = 0.1
N_PERCEPTIONS = 50                     # + one start-up perception 3 s earlier (an outlier)
CYCLES = [0.040, 0.044] * 20 + [5.0]   # 5.0 ms is the outlier to remove; median of the rest 0.042
# what each cycle took (reasoningPerformance's JSON fields); the last one took none (null age)
TAKEN = [1, 2] * 20 + [0]
AGES_MS = [5.0, 20.0] * 20 + [None]
ACTIONS = (["setDestination(post1)"] + ["drive(forward)"] * 10 + ["drive(spiral)"] * 3
           + ["drive(forward)"] + ["drive(spiral)"] * 2 + ["turn(left)", "drive(forward)", "station(dock)"])
PLANS = (["collectAndDeliverMail(receivedMission,post1,post4)", "collectMail(goingToSender,post1)",
          "goTo(setDestination,post1)"] + ["followPath(center)"] * 6
         + ["followPath(lost)", "goTo(watchdogOverflow,post1,21)", "goTo(default,post1,3)",
            "goTo(default,post1,4)", "mailUpdate(gotMail,post1)", "deliverMail(goingToReceiver,post4)"])
DELIVERED = ["mailUpdate(delivered,post4)", "mailUpdate(missionComplete,post1,post4)"]


def _string(text):
    S = TS.types["std_msgs/msg/String"]
    return TS.serialize_ros1(S(data=text), S.__msgtype__)


def _float(value, kind="Float32"):
    F = TS.types[f"std_msgs/msg/{kind}"]
    return TS.serialize_ros1(F(data=value), F.__msgtype__)


def _tf(t, parent, child, x, y, yaw):
    ty = TS.types
    stamp = ty["builtin_interfaces/msg/Time"](sec=T0_NS // 10**9 + int(t), nanosec=0)
    tr = ty["geometry_msgs/msg/TransformStamped"](
        header=ty["std_msgs/msg/Header"](seq=0, stamp=stamp, frame_id=parent), child_frame_id=child,
        transform=ty["geometry_msgs/msg/Transform"](
            translation=ty["geometry_msgs/msg/Vector3"](x=x, y=y, z=0.0),
            rotation=ty["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2),
                                                        w=math.cos(yaw / 2))))
    M = ty["tf2_msgs/msg/TFMessage"]
    return TS.serialize_ros1(M(transforms=[tr]), M.__msgtype__)


def write_bag(path, delivered=True, topics=None, cycle_type="String", malformed=True, bare_cycles=False):
    """A mission bag with known content; `topics` limits which topics it has. Cycles are the reasoner's
    JSON, or with `bare_cycles` (or a numeric `cycle_type`) the bare length of an older reasoner."""
    records = []  # (t, topic, msgtype, raw)

    def put(t, topic, msgtype, raw):
        if topics is None or topic.lstrip("/") in topics:
            records.append((t, topic, msgtype, raw))

    S = "std_msgs/msg/String"
    put(T0 - 3.0, "/perceptions", S, _string("battery(ok)"))
    for i in range(N_PERCEPTIONS):
        put(T0 + PERIOD_S * i, "/perceptions", S, _string("line(center) direction(post1,forward)"))
    for i, ms in enumerate(CYCLES):
        if cycle_type != "String":
            raw = _float(ms, cycle_type)
        elif bare_cycles:
            raw = _string(f"{ms}")
        else:
            raw = _string(json.dumps({"ms": ms, "perceptions": TAKEN[i], "oldest_age_ms": AGES_MS[i]}))
        put(T0 + 0.1 * i + 0.01, "reasoningPerformance", f"std_msgs/msg/{cycle_type}", raw)
    for i, a in enumerate(ACTIONS):
        put(T0 + 0.2 * i + 0.02, "/actions", S, _string(a))
    outbox = PLANS + (DELIVERED if delivered else [])
    for i, m in enumerate(outbox):
        put(T0 + 0.2 * i + 0.03, "/outbox", S, _string(f"<mid{i + 1},0,tell,BROADCAST,{m}>"))
    if malformed:
        put(T0 + 4.0, "/actions", S, _string("drive("))
        put(T0 + 4.1, "/outbox", S, _string("<mid99,0,tell,BROADCAST"))
    put(T0 - 1.0, "/inbox", S, _string("<m1,user,tell,BROADCAST,dockStation(post5)>"))
    put(T0 - 0.5, "/inbox", S, _string("<m2,user,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>"))
    for i in range(10):
        put(T0 + 0.5 * i, "/battery/charge_ratio", "std_msgs/msg/Float32", _float(0.9 - 0.01 * i))
    # the simulator's map -> odom (turned 90 degrees) and the driver's odom -> base_footprint:
    # the robot drives 1 m along odom x, which is map y, from map (1, 0)
    put(T0, "/tf", "tf2_msgs/msg/TFMessage", _tf(T0, "map", "odom", 1.0, 0.0, math.pi / 2))
    for i in range(11):
        put(T0 + 0.1 + 0.1 * i, "/tf", "tf2_msgs/msg/TFMessage",
            _tf(T0, "odom", "base_footprint", 0.1 * i, 0.0, 0.0))
    records.sort(key=lambda r: r[0])
    with Writer(str(path)) as w:
        conns = {}
        for t, topic, msgtype, raw in records:
            if topic not in conns:
                conns[topic] = w.add_connection(topic, msgtype, typestore=TS)
            w.write(conns[topic], T0_NS + round(t * 1e9), raw)
    return path


@pytest.fixture
def full_report(tmp_path):
    bag = write_bag(tmp_path / "run.bag")
    s, figures, summary = write_report(bag, tmp_path / "out")
    return s, figures, summary


def test_figures_numbers_from_a_known_bag(full_report):
    s, figures, summary = full_report
    # Figure 7: 50 periods of 100 ms; the 3 s start-up gap is the one outlier
    p = s.perception_periods_ms
    assert len(p.kept) == N_PERCEPTIONS - 1 and p.removed == pytest.approx((3000.0,))
    assert p.median == pytest.approx(100.0)
    # Figure 8: the planted 5 ms cycle is removed, the median of the rest is 0.042 ms
    c = s.cycle_lengths_ms
    assert s.cycles == len(CYCLES)
    assert c.removed == (5.0,) and len(c.kept) == 40
    assert c.median == pytest.approx(0.042)
    # Figure 9: plan executions by goal and plan
    assert s.plan_executions == len(PLANS) - 1          # gotMail is a milestone, not a plan
    assert s.plan_usage[("followPath", "center")] == 6
    assert list(s.plan_usage)[0] == ("followPath", "center")
    assert s.plan_usage[("goTo", "default")] == 2
    assert s.watchdog_overflows == 1
    # Figure 10: actions by kind
    assert s.actions == len(ACTIONS)
    assert s.actions_by_kind == {"drive(forward)": 12, "drive(spiral)": 5, "setDestination": 1,
                                 "turn(left)": 1, "station(dock)": 1}
    assert s.spiral_searches == 2
    assert s.delivered and s.missions_requested == 1
    assert len(s.malformed) == 2
    # path: composed map -> odom -> base_footprint, from (1, 0) to (1, 1)
    assert s.path[-1][1:] == pytest.approx((1.0, 1.0))
    assert s.distance_m == pytest.approx(1.0)
    assert s.battery[0][1] == pytest.approx(0.9) and len(s.battery) == 10


def test_summary_key_values(full_report):
    s, figures, summary = full_report
    text = summary.read_text()
    kv = parse_key_values(text)
    assert float(kv["perception_period_median_ms"]) == pytest.approx(100.0)
    assert float(kv["cycle_length_median_ms"]) == pytest.approx(0.042)
    assert kv["cycles"] == str(len(CYCLES))
    assert kv["actions"] == str(len(ACTIONS))
    assert kv["delivered"] == "true"
    assert kv["watchdog_overflows"] == "1"
    assert kv["spiral_searches"] == "2"
    # what the cycles took: 60 messages in 41 cycles; the oldest waited 5 or 20 ms
    assert float(kv["perception_messages_per_cycle_mean"]) == pytest.approx(60 / 41, rel=1e-5)
    assert (kv["perception_messages_per_cycle_p50"], kv["perception_messages_per_cycle_p99"],
            kv["perception_messages_per_cycle_max"]) == ("1", "2", "2")
    assert (kv["oldest_perception_age_ms_p50"], kv["oldest_perception_age_ms_p99"],
            kv["oldest_perception_age_ms_max"]) == ("5", "20", "20")
    assert kv["cycles_without_perception_fields"] == "0"
    assert "reasoner_kept_up" not in kv
    assert kv["top_plan"] == "followPath(center)"
    assert kv["top_action"] == "drive(forward)"
    assert kv["malformed"] == "2"
    assert kv["missing_topics"] == "none"
    assert text.splitlines()[0].startswith("perception_period_median_ms: ")
    # the paper's observations, measured
    assert ("the median wait is under the median perception period (100 ms), so the reasoner kept up, "
            "and even the p99 wait is under one period.") in text
    assert "!followPath(center) 42.9%" in text
    # Figure 8's caption, in the summary under the figure
    caption = text.split("](fig8_cycle_length.png)\n")[1].splitlines()[0]
    assert caption == ("  41 cycles; perception messages per cycle: mean 1.46, p50 1, p99 2, max 2; "
                       "oldest perception's age at cycle start: p50 5 ms, p99 20 ms, max 20 ms.")
    assert "fired 1 time." in text and "2 searches, 5 drive(spiral) actions" in text
    assert "`drive(`" in text  # the malformed action is listed


def test_pngs_are_written_and_are_images(full_report):
    s, figures, summary = full_report
    assert sorted(figures) == sorted(FIGS)
    for name in FIGS:
        path = summary.parent / name
        assert path.stat().st_size > 1000
        with Image.open(path) as im:
            assert im.format == "PNG" and im.size[0] > 100 and im.size[1] > 100
        assert f"]({name})" in summary.read_text()


def test_a_bag_of_bare_cycle_lengths_says_the_perception_fields_are_not_recorded(tmp_path):
    bag = write_bag(tmp_path / "old.bag", bare_cycles=True)
    s, figures, summary = write_report(bag, tmp_path / "out")
    text = summary.read_text()
    kv = parse_key_values(text)
    assert float(kv["cycle_length_median_ms"]) == pytest.approx(0.042)
    assert kv["cycles_without_perception_fields"] == str(len(CYCLES))
    for key in ("perception_messages_per_cycle_mean", "perception_messages_per_cycle_p99",
                "oldest_perception_age_ms_p50", "oldest_perception_age_ms_max"):
        assert kv[key] == "none", key
    assert "Whether the reasoner kept up is not known from this bag" in text
    assert "fig8_cycle_length.png" in figures
    assert "perception messages per cycle and their wait not recorded" in text.split("## Figures")[1]
    assert kv["malformed"] == "2"      # the bare lengths are not malformed: only the planted two


def test_a_reasoner_whose_perceptions_wait_a_whole_period_did_not_keep_up(tmp_path):
    from mailbot_report.mission_log import MissionLog
    from mailbot_report.report import observations
    log = MissionLog()
    for i in range(20):
        log.add(0.1 * i, "perceptions", "line(center)")
        log.add(0.1 * i + 0.05, "reasoningPerformance", json.dumps({"ms": 150.0, "perceptions": 2,
                                                                    "oldest_age_ms": 150.0}))
    text = "\n".join(observations(log.summary()))
    assert "so perceptions queued between cycles" in text and "kept up" not in text


def test_a_reasoner_that_kept_up_but_for_its_tail_says_both():
    from mailbot_report.mission_log import MissionLog
    from mailbot_report.report import observations
    log = MissionLog()
    for i in range(100):
        log.add(0.1 * i, "perceptions", "line(center)")
        age = 150.0 if i % 50 == 0 else 1.0   # 2 of 100 cycles found a message 1.5 periods old
        log.add(0.1 * i + 0.05, "reasoningPerformance", json.dumps({"ms": 0.1, "perceptions": 1,
                                                                    "oldest_age_ms": age}))
    text = "\n".join(observations(log.summary()))
    assert "so the reasoner kept up, though in 1% of the cycles a message had waited a whole period" in text


def test_float64_cycle_lengths_and_not_delivered(tmp_path):
    bag = write_bag(tmp_path / "f.bag", delivered=False, cycle_type="Float64", malformed=False)
    s, figures, summary = write_report(bag, tmp_path / "out")
    kv = parse_key_values(summary.read_text())
    assert float(kv["cycle_length_median_ms"]) == pytest.approx(0.042)
    assert kv["delivered"] == "false" and kv["malformed"] == "0"
    assert "was not delivered" in summary.read_text()


def test_bag_missing_topics_gives_what_it_can(tmp_path):
    bag = write_bag(tmp_path / "partial.bag", topics={"perceptions", "actions"})
    out = tmp_path / "out"
    out.mkdir()
    (out / "fig8_cycle_length.png").write_bytes(b"stale")  # from an earlier, fuller bag
    s, figures, summary = write_report(bag, out)
    assert sorted(figures) == ["fig10_action_usage.png", "fig7_perception_period.png"]
    assert not (out / "fig8_cycle_length.png").exists()
    text = summary.read_text()
    kv = parse_key_values(text)
    assert kv["missing_topics"] == "inbox,outbox,reasoningPerformance,battery/charge_ratio,tf/odom"
    assert kv["cycle_length_median_ms"] == "none" and kv["cycles"] == "0"
    assert kv["delivered"] == "false"
    assert float(kv["perception_period_median_ms"]) == pytest.approx(100.0)
    assert "Figure 8: reasoning-cycle length: not drawn (needs reasoningPerformance" in text
    assert "`reasoningPerformance`" in text.split("## Missing")[1]


def test_pose_tracker_composes_chains_and_refuses_unrooted_frames():
    tr = PoseTracker()
    assert tr.pose() is None
    tr.update("odom", "base_footprint", (1.0, 0.0, 0.0))
    assert tr.pose() is None                       # no map -> odom yet
    tr.update("/map", "odom", (2.0, 3.0, math.pi))
    assert tr.pose() == pytest.approx((1.0, 3.0, math.pi))
    tr.update("map", "base_footprint", (5.0, 5.0, 0.0))  # the simulator's direct transform wins
    assert tr.pose() == pytest.approx((5.0, 5.0, 0.0))


def test_cli_module_and_rosrun(tmp_path, capsys):
    bag = write_bag(tmp_path / "cli.bag")
    assert main([str(bag), "-o", str(tmp_path / "a")]) == 0
    assert (tmp_path / "a" / "summary.md").is_file()
    assert main([str(tmp_path / "nope.bag")]) == 2
    (tmp_path / "junk.bag").write_text("not a bag")
    assert main([str(tmp_path / "junk.bag"), "-o", str(tmp_path / "j")]) == 1
    assert "cannot read the bag" in capsys.readouterr().err
    # the installed entry point, default output directory beside the bag
    r = subprocess.run(["rosrun", "mailbot_report", "report", str(bag)], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    summary = tmp_path / "cli_report" / "summary.md"
    assert str(summary) in r.stdout
    assert parse_key_values(summary.read_text())["delivered"] == "true"
