"""Unit tests of mission_log: the section 6.4 statistics from timestamped agent-topic messages."""
import json
import math

import pytest

from mailbot_report.mission_log import MissionLog, action_kind, remove_outliers
from jasonpy import parse_term


def out(mid, content):
    return f"<mid{mid},0,tell,BROADCAST,{content}>"


def test_outliers_are_farther_than_three_mean_absolute_deviations_from_the_mean():
    values = [100.0, 101.0, 102.0, 103.0, 104.0, 105.0] * 5 + [900.0]
    o = remove_outliers(values)
    assert o.removed == (900.0,)
    assert len(o.kept) == 30
    mean = sum(values) / len(values)
    assert o.mean == pytest.approx(mean)
    assert o.mad == pytest.approx(sum(abs(v - mean) for v in values) / len(values))
    assert o.median == pytest.approx(102.5)


def test_outliers_keep_everything_when_all_values_are_equal_and_nothing_when_empty():
    assert remove_outliers([5.0] * 4).kept == (5.0,) * 4
    empty = remove_outliers([])
    assert empty.kept == () and empty.median is None


def test_a_value_just_inside_three_deviations_is_kept():
    # mean 0, values +-1 mostly; 3*MAD boundary computed by hand
    values = [-1.0, 1.0] * 10 + [3.0, -3.0]
    mad = sum(abs(v) for v in values) / len(values)  # mean is 0
    assert 3.0 <= 3 * mad  # so the +-3 stay
    assert remove_outliers(values).removed == ()


@pytest.mark.parametrize("text,kind", [
    ("drive(forward)", "drive(forward)"), ("drive(spiral)", "drive(spiral)"),
    ("turn(left)", "turn(left)"), ("station(dock)", "station(dock)"),
    ("setDestination(post4)", "setDestination"), ("setDestination(post1)", "setDestination"),
])
def test_action_kind(text, kind):
    assert action_kind(parse_term(text)) == kind


def test_perception_period_and_cycle_lengths():
    log = MissionLog()
    for i in range(11):
        log.add(1.0 + 0.05 * i, "/perceptions", "line(center)")
    for v in ("0.040", "0.044", 0.040, 0.044):
        log.add(2.0, "reasoningPerformance", v)
    s = log.summary()
    assert s.perceptions == 11
    assert s.perception_period_median_ms == pytest.approx(50.0)
    assert s.cycles == 4
    assert s.cycle_length_median_ms == pytest.approx(0.042)
    assert s.topics_seen == ("perceptions", "reasoningPerformance")
    # bare lengths (an older reasoner): what the cycles took is not known, and not made up
    assert s.cycles_without_perception_fields == 4 and not s.perception_fields_recorded
    assert s.perceptions_per_cycle.p50 is None and s.oldest_perception_age_ms.max is None


def test_cycles_say_how_many_perceptions_they_took_and_how_long_the_oldest_waited():
    log = MissionLog()
    taken = [1] * 97 + [3, 5, 0]
    ages = [float(i) for i in range(97)] + [250.0, 400.0, None]
    for i, (n, age) in enumerate(zip(taken, ages)):
        log.add(0.01 * i, "reasoningPerformance", json.dumps({"ms": 0.05, "perceptions": n, "oldest_age_ms": age}))
    s = log.summary()
    assert s.cycles == 100 and s.cycles_without_perception_fields == 0 and s.perception_fields_recorded
    per, age = s.perceptions_per_cycle, s.oldest_perception_age_ms
    assert (per.n, per.p50, per.p99, per.max) == (100, 1, 3, 5)
    assert per.mean == pytest.approx(105 / 100)
    # the cycle that took nothing has no age: 99 ages, nearest-rank p99 is the 99th smallest
    assert (age.n, age.p50, age.p99, age.max) == (99, 49.0, 400.0, 400.0)
    assert s.cycle_length_median_ms == pytest.approx(0.05)


@pytest.mark.parametrize("fields, reason", [
    ({"perceptions": 1, "oldest_age_ms": 1.0}, "cycle length"),
    ({"ms": -1, "perceptions": 1, "oldest_age_ms": 1.0}, "cycle length"),
    ({"ms": 0.1, "perceptions": -1, "oldest_age_ms": 1.0}, "perceptions"),
    ({"ms": 0.1, "perceptions": 1.5, "oldest_age_ms": 1.0}, "perceptions"),
    ({"ms": 0.1, "perceptions": True, "oldest_age_ms": 1.0}, "perceptions"),
    ({"ms": 0.1, "perceptions": 2, "oldest_age_ms": "soon"}, "oldest_age_ms"),
    ({"ms": 0.1, "perceptions": 2, "oldest_age_ms": None}, "oldest_age_ms"),
])
def test_bad_perception_fields_are_malformed_not_counted(fields, reason):
    log = MissionLog()
    log.add(0.0, "reasoningPerformance", json.dumps(fields))
    s = log.summary()
    assert s.cycles == 0 and len(s.malformed) == 1 and reason in s.malformed[0].reason


def test_plan_usage_goals_milestones_and_counts():
    log = MissionLog()
    msgs = ["collectAndDeliverMail(receivedMission,post1,post4)", "collectMail(goingToSender,post1)",
            "goTo(setDestination,post1)", "followPath(center)", "followPath(center)",
            "followPath(correct,left)", "goTo(watchdogOverflow,post1,21)", "goTo(default,post1,3)",
            "mailUpdate(gotMail,post1)", "deliverMail(goingToReceiver,post4)",
            "mailUpdate(delivered,post4)", "mailUpdate(missionComplete,post1,post4)"]
    for i, m in enumerate(msgs):
        log.add(float(i), "outbox", out(i, m))
    s = log.summary()
    assert s.plan_executions == 9
    assert list(s.plan_usage)[0] == ("followPath", "center")
    assert s.plan_usage[("followPath", "center")] == 2
    assert s.plan_usage[("followPath", "correct")] == 1
    assert s.goal_usage == {"followPath": 3, "goTo": 3, "collectAndDeliverMail": 1, "collectMail": 1,
                            "deliverMail": 1}
    assert s.watchdog_overflows == 1
    assert [m.what for m in s.milestones] == ["gotMail", "delivered", "missionComplete"]
    assert s.milestones[2].args == ("post1", "post4")
    assert s.delivered and s.deliveries == 1 and s.missions_complete == 1
    assert [(p.name, p.start, p.end) for p in s.phases] == [
        ("idle", 0.0, 1.0), ("toSender", 1.0, 9.0), ("toReceiver", 9.0, 11.0), ("idle", 11.0, 11.0)]


def test_not_delivered_without_the_milestone():
    log = MissionLog()
    log.add(0.0, "outbox", out(1, "collectMail(goingToSender,post1)"))
    log.add(0.0, "inbox", "<m2,user,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>")
    s = log.summary()
    assert not s.delivered and s.missions_requested == 1


def test_battery_phases_through_docking():
    log = MissionLog()
    for t, m in [(1, "deliverMail(goingToReceiver,post4)"), (2, "batteryLow(duringMission,post5)"),
                 (3, "chargeBattery(goingToDock,post5)"), (5, "mailUpdate(docked,post5)"),
                 (9, "chargeBattery(undock)"), (10, "mailUpdate(undocked)"),
                 (10, "mailUpdate(resumingMission,post1,post4)"), (11, "deliverMail(goingToReceiver,post4)")]:
        log.add(float(t), "outbox", out(t, m))
    log.add(12.0, "battery/charge_ratio", 0.5)
    s = log.summary()
    # the log starts with the first message, already in toReceiver; undocked and resumingMission
    # share a time, so the zero-length idle between them is not a phase
    assert [(p.name, p.start) for p in s.phases] == [
        ("toReceiver", 1.0), ("toDock", 2.0), ("charging", 5.0), ("resuming", 10.0), ("toReceiver", 11.0)]
    assert s.phases[-1].end == 12.0
    assert s.battery_lows == 1
    assert s.battery == ((12.0, 0.5),)


def test_spiral_searches_are_runs_of_spiral_actions():
    log = MissionLog()
    seq = ["drive(forward)", "drive(spiral)", "drive(spiral)", "drive(spiral)", "drive(forward)",
           "drive(spiral)", "turn(left)", "drive(spiral)", "drive(spiral)"]
    for i, a in enumerate(seq):
        log.add(float(i), "actions", a)
    s = log.summary()
    assert s.spiral_actions == 6
    assert s.spiral_searches == 3
    assert s.actions_by_kind == {"drive(spiral)": 6, "drive(forward)": 2, "turn(left)": 1}


def test_malformed_messages_are_counted_not_raised():
    log = MissionLog()
    log.add(0.0, "actions", "drive(")
    log.add(0.1, "actions", "drive")          # drive without a direction
    log.add(0.2, "actions", "X")
    log.add(0.3, "outbox", "<mid9,0,tell,BROADCAST")
    log.add(0.4, "outbox", "followPath(center)")
    log.add(0.5, "inbox", "<m1,user,tell,BROADCAST,dock(>")
    log.add(0.6, "reasoningPerformance", "fast")
    log.add(0.7, "battery/charge_ratio", "nan")
    log.add(0.8, "actions", "drive(forward)")
    log.add(0.9, "actions", "drive(Dir)")     # not ground: no node would act on it
    log.add(1.0, "perceptions", "line(center")
    log.add(1.1, "perceptions", "line(center) postPoint(post3, post2)")
    s = log.summary()
    assert s.actions == 1
    assert s.plan_executions == 0
    assert [m.topic for m in s.malformed] == ["actions", "actions", "actions", "outbox", "outbox",
                                              "inbox", "reasoningPerformance", "battery/charge_ratio",
                                              "actions", "perceptions"]
    assert s.malformed[0].text == "drive(" and "does not parse" in s.malformed[0].reason
    assert "the variable Dir" in s.malformed[8].reason
    assert s.perceptions == 2   # the malformed one reached the reasoner all the same


def test_path_distance_and_missing_topics():
    log = MissionLog()
    log.add_pose(0.0, 0.0, 0.0)
    log.add_pose(1.0, 3.0, 4.0)
    log.add_pose(2.0, 3.0, 0.0)
    log.mark_seen("/actions")
    s = log.summary()
    assert s.distance_m == pytest.approx(9.0)
    assert s.duration_s == pytest.approx(2.0)
    assert "actions" not in s.missing() and "perceptions" in s.missing()
    assert s.perception_period_median_ms is None and not s.perception_fields_recorded


def test_empty_log_summary():
    s = MissionLog().summary()
    assert s.cycles == 0 and s.actions == 0 and s.phases == () and not s.delivered
    assert math.isclose(s.distance_m, 0.0)
