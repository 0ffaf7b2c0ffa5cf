"""The action translator's rule: drive for a short while, turn until centred, ignore during a turn, stop on junk."""
import pytest

from jasonpy.wire import WireError

from mailbot_actions.translation import (STOP, Dock, SetDestination, Speeds, Translator, Undock, Velocity,
                                         line_states)

S = Speeds(drive_time=0.5, turn_timeout=3.0)


def make():
    logs = []
    return Translator(S, log=lambda level, msg: logs.append((level, msg))), logs


def test_drive_forward_lasts_drive_time_then_stops_once():
    t, _ = make()
    assert t.on_action("drive(forward)", 0.0) == [Velocity(S.forward, 0.0)]
    assert t.tick(0.2) == [Velocity(S.forward, 0.0)]
    assert t.tick(0.49) == [Velocity(S.forward, 0.0)]
    assert t.tick(0.51) == [STOP]
    assert t.tick(0.6) == []  # idle: nothing sent, nothing stale


def test_a_new_drive_replaces_and_extends_the_old():
    t, _ = make()
    t.on_action("drive(forward)", 0.0)
    assert t.on_action("drive(left)", 0.4) == [Velocity(S.correct_linear, S.correct_angular)]
    assert t.tick(0.8) == [Velocity(S.correct_linear, S.correct_angular)]
    assert t.on_action("drive(right)", 0.85) == [Velocity(S.correct_linear, -S.correct_angular)]
    assert t.tick(1.36) == [STOP]
    assert t.tick(1.4) == []


def test_a_stop_during_a_drive_waits_for_the_drive_to_complete():
    # The agent's path-following plan says drive(stop) while the post it is leaving is still in view.
    t, logs = make()
    t.on_action("drive(forward)", 0.0)
    assert t.on_action("drive(stop)", 0.1) == []
    assert t.tick(0.3) == [Velocity(S.forward, 0.0)]
    assert t.tick(0.51) == [STOP]
    assert any("ignored drive(stop)" in m for _, m in logs)
    assert t.on_action("drive(stop)", 0.6) == [STOP]  # no drive under way: obeyed at once


def test_spiral_widens_toward_the_side_the_line_was_last_seen():
    t, _ = make()
    t.on_line("right", 0.0)
    t.on_line("lost", 0.1)
    rates = [t.on_action("drive(spiral)", 0.1 + 5.0 * i)[0].angular for i in range(4)]
    assert all(r < 0 for r in rates)                     # right = clockwise
    assert abs(rates[0]) > abs(rates[1]) > abs(rates[2]) > abs(rates[3])   # widening
    assert rates[0] == pytest.approx(-S.spiral_angular)


def test_spiral_widens_with_search_time_not_with_the_number_of_calls():
    import math
    t, _ = make()
    t.on_line("lost", 0.0)
    first = t.on_action("drive(spiral)", 0.0)[0].angular
    for i in range(1, 20):                               # the agent asks ten times a second
        t.on_action("drive(spiral)", 0.1 * i)
    after_2s = t.on_action("drive(spiral)", 2.0)[0].angular
    assert after_2s < first and after_2s > 0.8 * first   # 20 calls in 2 s: still a tight spiral
    # Archimedean: the radius (v / rate) grows so that loops are spiral_pitch apart.
    def radius(time):
        return S.spiral_linear / t.spiral_rate(time)
    time, turned, dt = 30.0, 0.0, 0.001
    while turned < 2 * math.pi:                                   # drive one whole loop from 30 s on
        turned += t.spiral_rate(time) * dt
        time += dt
    assert radius(time) - radius(30.0) == pytest.approx(S.spiral_pitch, rel=0.02)
    t.on_line("left", 1.0)                               # a blip (one sample of a flickering diode)...
    t.on_line("lost", 1.05)
    blip = t.on_action("drive(spiral)", 1.1)[0]
    assert blip.angular == pytest.approx(first * t.spiral_rate(1.1) / S.spiral_angular)  # ...goes on: same spiral
    t.on_line("left", 2.0)                               # found (left side) and kept in view, then lost again
    t.on_line("left", 2.05 + S.search_found_time)
    t.on_line("lost", 2.5 + S.search_found_time)
    again = t.on_action("drive(spiral)", 2.6 + S.search_found_time)[0]
    assert again.angular == pytest.approx(S.spiral_angular)  # tight again, and to the left now


def test_turn_keeps_turning_until_the_line_leaves_and_comes_back_to_centre():
    t, logs = make()
    t.on_line("center", 0.0)
    assert t.on_action("turn(left)", 0.0) == [Velocity(0.0, S.turn_angular)]
    assert t.on_line("center", 0.1) == []          # still on the line it was on
    assert t.tick(0.2) == [Velocity(0.0, S.turn_angular)]
    assert t.tick(1.9) == [Velocity(0.0, S.turn_angular)]   # no drive_time limit while turning
    assert t.on_line("lost", 0.5) == []
    assert t.on_line("right", 0.9) == []
    # Centred: it drives on along the found line to leave the post, still ignoring turn requests.
    assert t.on_line("center", 1.2) == [Velocity(S.forward, 0.0)]
    assert t.turning and t.on_action("turn(left)", 1.5) == []
    # the exit follows the line it found: a turn that stopped short of its heading is corrected
    assert t.on_line("left", 1.6) == [Velocity(S.correct_linear, S.correct_angular)]
    assert t.tick(1.7) == [Velocity(S.correct_linear, S.correct_angular)]
    assert t.on_line("lost", 1.75) == []            # nothing to follow: the last command holds
    assert t.on_line("center", 1.8) == [Velocity(S.forward, 0.0)]
    assert t.tick(1.9) == [Velocity(S.forward, 0.0)]
    assert t.tick(1.96) == [STOP]
    assert not t.turning and t.tick(2.0) == []
    assert logs[-1][0] == "info" and "turn(left) ended" in logs[-1][1] and "turn(left) x1" in logs[-1][1]


def test_turn_without_exit_drive_stops_at_the_centre():
    t = Translator(Speeds(turn_exit_time=0.0))
    t.on_line("lost", 0.0)
    t.on_action("turn(right)", 0.0)
    assert t.on_line("center", 1.1) == [STOP]
    assert not t.turning


def test_a_wobble_at_the_start_of_a_turn_does_not_end_it():
    # the line slips off the centre diode and back within the first degrees (a crossing tape, the
    # robot a centimetre off the line): not the line the turn is looking for
    t, _ = make()
    t.on_line("center", 0.0)
    t.on_action("turn(right)", 0.0)
    assert t.on_line("left", 0.1) == [] and t.on_line("center", 0.2) == []
    assert t.turning and t.tick(0.5) == [Velocity(0.0, -S.turn_angular)]
    minimum = S.turn_min_angle / S.turn_angular
    assert t.on_line("center", minimum - 0.05) == []
    assert t.on_line("center", minimum + 0.05) == [Velocity(S.forward, 0.0)]


def test_turn_from_off_the_line_stops_at_the_first_centre():
    t, _ = make()
    t.on_line("lost", 0.0)
    t.on_action("turn(right)", 0.0)
    assert t.tick(0.1) == [Velocity(0.0, -S.turn_angular)]
    assert t.on_line("center", 1.1) == [Velocity(S.forward, 0.0)]


def test_conflicting_actions_during_a_turn_are_ignored_and_listed_in_the_log():
    t, logs = make()
    t.on_line("lost", 0.0)
    t.on_action("turn(left)", 0.0)
    assert t.on_action("drive(stop)", 0.1) == []
    assert t.on_action("drive(stop)", 0.2) == []
    assert t.on_action("drive(forward)", 0.3) == []
    assert t.on_action("setDestination(post4)", 0.35) == [SetDestination("post4")]  # no conflict
    assert t.tick(0.4) == [Velocity(0.0, S.turn_angular)]
    t.on_line("center", 1.1)
    t.tick(1.1 + S.turn_exit_time + 0.01)
    summary = logs[-1][1]
    assert "drive(stop) x2" in summary and "drive(forward) x1" in summary


def test_station_during_a_turn_ends_the_turn_and_docks():
    # ignored, the agent (which believes docked once it sent it) would wait on no dock for a charge
    t, logs = make()
    t.on_line("lost", 0.0)
    t.on_action("turn(left)", 0.0)
    t.on_action("drive(stop)", 0.1)
    assert t.on_action("station(dock)", 0.3) == [STOP, Dock()]
    assert not t.turning and "station(dock) came" in logs[-1][1] and "drive(stop) x1" in logs[-1][1]
    assert t.tick(0.4) == []      # nothing left to repeat: the Create's Seek Dock drives


def test_turn_gives_up_after_the_timeout():
    t, logs = make()
    t.on_line("lost", 0.0)
    t.on_action("turn(left)", 0.0)
    assert t.tick(2.9) == [Velocity(0.0, S.turn_angular)]
    assert t.tick(3.1) == [STOP]
    assert not t.turning and logs[-1][0] == "warn" and "timed out" in logs[-1][1]
    assert t.on_action("drive(forward)", 3.2) == [Velocity(S.forward, 0.0)]  # accepted again


def test_station_and_destination():
    t, _ = make()
    t.on_action("drive(forward)", 0.0)
    assert t.on_action("station(dock)", 0.1) == [STOP, Dock()]
    assert t.tick(0.2) == []                       # the drive does not resume over the dock
    assert t.on_action("station(undock)", 1.0) == [Undock()]
    assert t.on_action("setDestination(post4)", 1.0) == [SetDestination("post4")]
    assert t.on_action('setDestination("t24")', 1.0) == [SetDestination("t24")]


@pytest.mark.parametrize("action", [
    "fly(up)", "drive(sideways)", "drive", "drive(forward,fast)", "turn(forward)", "station(park)",
    "drive(forward", "setDestination(at(x))", "", "Drive(forward)", "drive(X)", "drive(-x)", "setDestination(_)",
])
def test_unknown_or_malformed_actions_stop_the_robot(action):
    t, logs = make()
    t.on_action("drive(forward)", 0.0)
    assert t.on_action(action, 0.1) == [STOP]
    assert t.tick(0.2) == []                       # the old drive is not resumed
    assert logs[-1][0] == "error" and "stopping" in logs[-1][1]


def test_unknown_action_aborts_a_turn_too():
    t, logs = make()
    t.on_line("lost", 0.0)
    t.on_action("turn(left)", 0.0)
    assert t.on_action("jump(high)", 0.1) == [STOP]
    assert not t.turning and "aborting turn(left)" in logs[-1][1]


def test_non_ground_actions_are_refused_naming_the_variable():
    t, logs = make()
    assert t.on_action("drive(Dir)", 0.0) == [STOP]
    assert "the variable Dir" in logs[-1][1]


def test_line_states_are_read_from_perception_messages_with_the_agent_parser():
    assert line_states("line(center) postPoint(post3, post2)") == ["center"]
    assert line_states("battery(ok) direction(post4,left)") == []
    assert line_states("line(3) line(left)") == ["left"]     # not a state: as if absent


@pytest.mark.parametrize("text", ["line(center", "line(X)", "line(center)battery(ok)"])
def test_a_malformed_perception_message_is_refused_whole_and_changes_nothing(text):
    t, _ = make()
    t.on_line("lost", 0.0)
    t.on_action("turn(left)", 0.0)
    with pytest.raises(WireError):
        t.on_perceptions(text, 0.1)
    assert t.line == "lost" and t.turning


def test_perceptions_drive_the_turn_as_line_states_do():
    t, _ = make()
    t.on_line("center", 0.0)
    t.on_action("turn(left)", 0.0)
    assert t.on_perceptions("line(left) battery(ok)", 0.1) == []
    assert t.on_perceptions("battery(ok) line(center)", 1.2) == [Velocity(S.forward, 0.0)]


# -- action feedback: every request answered once ---------------------------------------------------

def answers(t):
    return [(a.request, a.ok, a.timed_out) for a in t.take_answers()]


def test_a_drive_request_succeeds_when_its_short_distance_is_done():
    t, _ = make()
    t.on_action("drive(forward)", 0.0, request=1)
    assert answers(t) == [] and t.tick(0.4) == [Velocity(S.forward, 0.0)] and answers(t) == []
    assert t.tick(0.51) == [STOP] and answers(t) == [(1, True, False)]
    t.on_action("drive(stop)", 0.6, request=2)      # nothing under way: done at once
    assert answers(t) == [(2, True, False)]


def test_a_stop_request_during_a_drive_succeeds_when_the_drive_is_done():
    t, _ = make()
    t.on_action("drive(forward)", 0.0, request=1)
    t.on_action("drive(stop)", 0.1, request=2)
    assert answers(t) == []
    t.tick(0.6)
    assert answers(t) == [(1, True, False), (2, True, False)]


def test_a_turn_request_succeeds_when_centred_and_off_the_post_and_times_out_otherwise():
    t, _ = make()
    t.on_line("center", 0.0)
    t.on_action("turn(left)", 0.0, request=1)
    t.on_line("right", 0.5)
    t.on_line("center", 1.0)
    assert answers(t) == []                       # centred, still driving off the post
    t.tick(1.0 + S.turn_exit_time + 0.01)
    assert answers(t) == [(1, True, False)]
    t.on_action("turn(right)", 2.0, request=2)
    t.tick(2.0 + S.turn_timeout + 0.1)
    got = t.take_answers()
    assert [(a.request, a.ok, a.timed_out) for a in got] == [(2, False, True)]
    assert "turn(right) timed out after 3.0 s" in got[0].reason


def test_dock_succeeds_when_the_create_reports_charging_and_times_out_when_it_does_not():
    t, _ = make()
    t.on_charging(False, 0.0)
    assert t.on_action("station(dock)", 0.0, request=1) == [STOP, Dock()]
    t.tick(1.0)
    assert answers(t) == []
    t.on_charging(True, 2.0)
    assert answers(t) == [(1, True, False)]
    t.on_action("station(undock)", 3.0, request=2)
    t.on_charging(False, 4.0)
    assert answers(t) == [(2, True, False)]
    t.on_action("station(dock)", 5.0, request=3)
    t.tick(5.0 + S.station_timeout - 0.1)
    assert answers(t) == []
    t.tick(5.0 + S.station_timeout + 0.1)
    got = t.take_answers()
    assert [(a.request, a.ok, a.timed_out) for a in got] == [(3, False, True)]
    assert "did not report charging within 30 s" in got[0].reason


@pytest.mark.parametrize("action", ["fly(away)", "drive(sideways)", "drive(", "station(park)"])
def test_an_action_it_does_not_know_fails_at_once_naming_why(action):
    t, _ = make()
    assert t.on_action(action, 0.0, request=7) == [STOP]
    got = t.take_answers()
    assert [(a.request, a.ok) for a in got] == [(7, False)] and got[0].reason


def test_set_destination_succeeds_at_once_also_during_a_turn():
    t, _ = make()
    t.on_action("turn(left)", 0.0, request=1)
    assert t.on_action("setDestination(post4)", 0.1, request=2) == [SetDestination("post4")]
    assert answers(t) == [(2, True, False)] and t.turning


def test_a_motion_request_during_a_turn_takes_over_and_the_turn_fails_as_superseded():
    # with feedback the agent waits for the turn: a drive now comes from an intention that replaced it
    t, _ = make()
    t.on_action("turn(left)", 0.0, request=1)
    assert t.on_action("drive(forward)", 0.2, request=2) == [Velocity(S.forward, 0.0)]
    got = t.take_answers()
    assert [(a.request, a.ok) for a in got] == [(1, False)] and "superseded by drive(forward)" in got[0].reason
    assert not t.turning
    t.tick(0.8)
    assert answers(t) == [(2, True, False)]


def test_every_request_is_answered_exactly_once_whatever_the_sequence():
    import random
    rng = random.Random(4)
    actions = ["drive(forward)", "drive(stop)", "drive(spiral)", "turn(left)", "station(dock)",
               "station(undock)", "setDestination(post2)", "bogus(1)"]
    t, _ = make()
    now, got = 0.0, []
    for n in range(300):
        now += rng.uniform(0.0, 0.4)
        t.on_action(rng.choice(actions), now, request=n)
        if rng.random() < 0.3:
            t.on_line(rng.choice(["center", "left", "lost"]), now)
        if rng.random() < 0.1:
            t.on_charging(rng.random() < 0.5, now)
        t.tick(now)
        got += t.take_answers()
    for _ in range(200):
        now += 1.0
        t.tick(now)
        got += t.take_answers()
    assert sorted(a.request for a in got) == list(range(300))


def test_a_turn_request_is_answered_only_once_the_post_is_out_of_sight():
    t, _ = make()
    t.on_perceptions("line(center) postPoint(post2,post1)", 0.0)
    t.on_action("turn(left)", 0.0, request=1)
    t.on_perceptions("line(left) postPoint(post2,post1)", 0.5)
    t.on_perceptions("line(center) postPoint(post2,post1)", 1.0)
    end = 1.0 + S.turn_exit_time + 0.01
    assert t.tick(end) == [Velocity(S.forward, 0.0)] and answers(t) == []   # still on the post: drive on
    t.on_perceptions("battery(ok)", end)                    # another node's message changes nothing
    assert t.tick(end + 0.1) == [Velocity(S.forward, 0.0)] and answers(t) == []
    t.on_perceptions("line(center)", end + 0.2)              # out of view: the agent's latched view lags
    assert t.tick(end + 0.2 + S.post_clear_time - 0.01) == [Velocity(S.forward, 0.0)] and answers(t) == []
    assert t.tick(end + 0.2 + S.post_clear_time) == [STOP] and answers(t) == [(1, True, False)]


def test_a_turn_without_request_drives_off_the_post_too():
    # the agent, still perceiving the post when told nothing, would turn again, off the line it found
    t, _ = make()
    t.on_perceptions("line(center) postPoint(post2,post1)", 0.0)
    t.on_action("turn(left)", 0.0)
    t.on_perceptions("line(left) postPoint(post2,post1)", 1.0)
    t.on_perceptions("line(center) postPoint(post2,post1)", 1.5)   # past turn_min_angle
    end = 1.5 + S.turn_exit_time + 0.01
    assert t.tick(end) == [Velocity(S.forward, 0.0)]
    assert t.on_action("turn(left)", end) == [] and t.turning     # the agent's repeat: ignored
    t.on_perceptions("line(center)", end + 0.1)
    assert t.tick(end + 0.1 + S.post_clear_time) == [STOP] and not t.turning


def test_turn_around_passes_a_branch_on_its_left():
    t = Translator(Speeds())      # the default timeout: a U-turn takes over 5 s
    t.on_perceptions("line(center) postPoint(post3,post2)", 0.0)
    t.on_action("turn(around)", 0.0)
    assert t.tick(0.05) == [Velocity(0.0, S.turn_angular)]          # counter-clockwise, as turn(left)
    t.on_line("left", 1.0)
    assert t.on_line("center", 1.5) == [] and t.tick(1.6) == [Velocity(0.0, S.turn_angular)]  # the branch at 90 deg
    t.on_line("right", 2.0)
    assert t.on_line("center", S.turn_around_min_angle / S.turn_angular + 0.1) == [Velocity(S.forward, 0.0)]


def test_a_turn_request_still_on_the_post_at_its_timeout_fails():
    t, _ = make()
    t.on_perceptions("line(right) postPoint(post2,post1)", 0.0)
    t.on_action("turn(left)", 0.0, request=1)
    t.on_perceptions("line(center) postPoint(post2,post1)", 1.5)   # past turn_min_angle: the centred line counts
    t.tick(S.turn_timeout - 0.1)
    assert answers(t) == []
    t.tick(S.turn_timeout + 0.1)
    got = t.take_answers()
    assert [(a.request, a.ok, a.timed_out) for a in got] == [(1, False, True)] and "still on the post" in got[0].reason



def test_drive_forward_keeps_to_the_line_while_it_lasts():
    # leaving a post straight on, the agent drives forward blind while the code is in view: the
    # translator steers back to the line meanwhile, as drive(left|right) would
    t, _ = make()
    t.on_line("right", 0.0)
    assert t.on_action("drive(forward)", 0.0) == [Velocity(S.correct_linear, -S.correct_angular)]
    assert t.on_line("center", 0.1) == [Velocity(S.forward, 0.0)]
    assert t.on_line("lost", 0.2) == []                       # nothing to follow: straight on
    assert t.tick(0.3) == [Velocity(S.forward, 0.0)]
    assert t.on_line("left", 0.6) == []                       # the drive is over (drive_time)
    t.on_action("drive(left)", 0.7)
    assert t.on_line("right", 0.8) == []                      # only drive(forward) is steered


def test_a_turn_told_as_the_create_backs_off_its_dock_turns_back_on_the_post():
    # undocking, the Create backs off 25 cm and takes no cmd_vel; the agent, which saw the dock's
    # post as it began backing, says turn(around). Turned there, on bare tape, the agent saw the line
    # lost through the whole turn and ran its search plans
    t, _ = make()
    t.on_perceptions("line(lost) postPoint(post5,post3)", 0.0)
    assert t.on_action("station(undock)", 0.0) == [Undock()]
    t.on_perceptions("line(lost) postPoint(post5,post3)", 0.1)
    assert t.on_action("turn(around)", 0.1) == [] and t.turning
    t.on_perceptions("line(center)", 0.6)                                   # the code out of view
    assert t.tick(S.undock_backoff_time - 0.01) == []                       # the back-off owns the wheels
    t.on_perceptions("line(center)", S.undock_backoff_time)
    assert t.on_line("center", S.undock_backoff_time) == []
    back = S.undock_backoff_time + 0.02
    assert t.tick(back) == [Velocity(S.forward, 0.0)]                       # back along the line...
    assert t.on_perceptions("line(left)", back + 0.1) == [Velocity(S.correct_linear, S.correct_angular)]
    t.on_perceptions("line(center) postPoint(post5,post3)", back + 1.0)    # ...until the code is in view
    lead = S.post_lead / S.forward
    assert t.tick(back + 1.0) == [Velocity(S.forward, 0.0)]
    assert t.tick(back + 1.0 + lead + 0.01) == [Velocity(0.0, S.turn_angular)]   # then it turns, on the post
    assert t.turning


def test_a_turn_told_without_an_undock_starts_at_once():
    t, _ = make()
    t.on_perceptions("line(center) postPoint(post5,post3)", 0.0)
    assert t.on_action("turn(around)", 0.0) == [Velocity(0.0, S.turn_angular)]
    t.on_action("station(dock)", 1.0)
    t.on_perceptions("line(center) postPoint(post5,post3)", 2.0)
    assert t.on_action("turn(around)", 2.0) == [Velocity(0.0, S.turn_angular)]    # docking cleared it


def test_another_turn_told_while_turning_on_a_post_turns_the_new_way_counting_the_angle_turned():
    # the battery ran low as the robot turned right at post3: the dock is behind now
    t, logs = make()
    t.on_perceptions("line(center) postPoint(post3,post5)", 0.0)
    t.on_action("turn(right)", 0.0)
    t.on_perceptions("line(lost) postPoint(post3,post5)", 0.5)
    assert t.on_action("turn(right)", 1.0) == []                    # told again: nothing new
    assert t.on_action("turn(around)", 1.0) == [Velocity(0.0, S.turn_angular)]
    assert "turning around instead" in logs[-1][1]
    # back past where it started (0.6 rad turned right) before the U-turn's own minimum counts
    t.on_perceptions("line(center) postPoint(post3,post5)", 1.5)
    t.on_perceptions("line(lost) postPoint(post3,post5)", 1.6)
    needed = (S.turn_around_min_angle + 1.0 * S.turn_angular) / S.turn_angular
    assert t.on_perceptions("line(center) postPoint(post3,post5)", 1.0 + needed - 0.05) == []
    t.on_perceptions("line(lost) postPoint(post3,post5)", 1.0 + needed - 0.02)
    assert t.on_perceptions("line(center) postPoint(post3,post5)", 1.0 + needed + 0.05) == [Velocity(S.forward, 0.0)]


def test_the_same_way_round_a_new_turn_goes_on_with_its_own_minimum_from_where_the_first_began():
    t, _ = make()
    t.on_perceptions("line(center) postPoint(post3,post5)", 0.0)
    t.on_action("turn(left)", 0.0)
    t.on_perceptions("line(lost) postPoint(post3,post5)", 0.5)
    assert t.on_action("turn(around)", 1.0) == [Velocity(0.0, S.turn_angular)]
    minimum = S.turn_around_min_angle / S.turn_angular
    assert t.on_perceptions("line(center) postPoint(post3,post5)", minimum - 0.05) == []    # a branch
    t.on_perceptions("line(lost) postPoint(post3,post5)", minimum - 0.02)
    assert t.on_perceptions("line(center) postPoint(post3,post5)", minimum + 0.05) == [Velocity(S.forward, 0.0)]


def test_no_change_of_turn_on_the_first_post_seen_nor_once_the_new_line_is_found():
    # postPoint(P,unknown): the navigator reads the heading off the code as the robot turns, its answer
    # follows it; and off the line found, the turn is as good as done
    t, _ = make()
    t.on_perceptions("line(center) postPoint(t12,unknown)", 0.0)
    t.on_action("turn(around)", 0.0)
    t.on_perceptions("line(lost) postPoint(t12,unknown)", 0.5)
    assert t.on_action("turn(left)", 1.0) == [] and t._turn.action == "turn(around)"
    t2, _ = make()
    t2.on_perceptions("line(lost) postPoint(post3,post5)", 0.0)
    t2.on_action("turn(right)", 0.0)
    t2.on_perceptions("line(center) postPoint(post3,post5)", 1.5)            # found: driving off
    assert t2.on_action("turn(around)", 1.6) == [] and t2._turn.action == "turn(right)"


def test_without_a_back_off_to_wait_for_a_turn_after_undocking_starts_at_once():
    # robot.launch: its create_driver turns the robot round itself after backing off
    t = Translator(Speeds(undock_backoff_time=0.0))
    t.on_perceptions("line(center) postPoint(post5,post3)", 0.0)
    t.on_action("station(undock)", 0.0)
    assert t.on_action("turn(around)", 0.1) == [Velocity(0.0, S.turn_angular)]


def test_a_code_out_of_view_for_a_frame_on_the_approach_does_not_restart_the_post_lead():
    # tunnels mission 183: the code first read, lost for a frame, read again; the lead restarted from
    # the second read carried the turn 5 cm past a corner's post, off the tape
    t, _ = make()
    t.on_action("drive(forward)", 0.9)
    t.on_perceptions("line(center) postPoint(post3,post2)", 1.0)      # first read: 5 cm to go
    t.on_perceptions("line(center)", 1.1)                             # out of view for a frame
    t.on_perceptions("line(center) postPoint(post3,post2)", 1.2)      # 4 cm driven since the first read
    assert t.on_action("turn(right)", 1.2) == [Velocity(S.forward, 0.0)]
    left = S.post_lead - 0.2 * S.forward
    assert t.tick(1.2 + left / S.forward + 0.01) == [Velocity(0.0, -S.turn_angular)]


def test_the_code_back_in_view_just_past_the_post_the_robot_stopped_on_is_no_new_arrival():
    # tunnels mission 65: stopped on the sender's post, the code dropped out of view as the agent
    # took the mail; it drove on 2 cm and read the code again. Taken for a new arrival, the U-turn
    # told then drove 5 cm on first, beyond the code's view, and the agent searched for the line
    t, _ = make()
    t.on_action("drive(forward)", 0.0)
    t.on_perceptions("line(center) postPoint(post3,post2)", 0.1)
    t.on_action("drive(stop)", 0.2)
    assert t.tick(0.36) == [STOP]                                     # over the post
    t.on_perceptions("line(center)", 0.5)
    t.on_action("drive(forward)", 0.6)
    t.on_perceptions("line(center) postPoint(post3,post2)", 0.7)
    assert t.on_action("turn(around)", 0.7) == [Velocity(0.0, S.turn_angular)]   # on the post: at once


def test_another_post_coming_into_view_is_a_new_arrival_with_its_lead():
    t, _ = make()
    t.on_action("drive(forward)", 0.0)
    t.on_perceptions("line(center) postPoint(post3,post2)", 0.1)
    t.on_action("drive(stop)", 0.2)
    assert t.tick(0.36) == [STOP]
    t.on_perceptions("line(center)", 0.5)
    t.on_action("drive(forward)", 0.6)
    t.on_perceptions("line(center) postPoint(post4,post3)", 0.7)
    assert t.on_action("turn(right)", 0.7) == [Velocity(S.forward, 0.0)]          # drives on to it first


def _arrive_and_turn_right_on_the_post(t):
    """Along the tape onto post t24, then a turn(right) on it for 1 s (0.6 rad)."""
    t.on_perceptions("line(center)", 0.0)
    t.on_action("drive(forward)", 0.2)
    t.on_perceptions("line(center) postPoint(t24,t23)", 0.4)
    t.on_action("drive(stop)", 0.4)
    assert t.tick(0.5) == [Velocity(S.forward, 0.0)] and t.tick(0.66) == [STOP]    # the lead: over the post
    assert t.on_action("turn(right)", 1.0) == [Velocity(0.0, -S.turn_angular)]
    t.on_perceptions("line(right) postPoint(t24,t23)", 1.5)
    assert t.tick(1.95) == [Velocity(0.0, -S.turn_angular)]


def test_dock_told_as_the_robot_turns_on_the_post_turns_back_to_the_tape_first():
    # tunnels mission 81: the battery ran low as the robot turned on the dock's post; docked 40 deg off
    # the tape, it backed off diagonally, 16.7 cm off it, and searched twice
    t, logs = make()
    _arrive_and_turn_right_on_the_post(t)
    assert t.on_action("station(dock)", 2.0) == [Velocity(0.0, S.turn_angular)]   # back the way it came
    assert not t.turning and "turning +34 deg back" in logs[-1][1]
    back = 1.0                                                                     # as long as it turned
    assert t.on_action("drive(stop)", 2.1) == [] and t.on_action("turn(right)", 2.2) == []   # ignored
    assert t.tick(2.0 + back - 0.01) == [Velocity(0.0, S.turn_angular)]
    assert t.tick(2.0 + back + 0.01) == [STOP, Dock()]
    assert "drive(stop) x1, turn(right) x1" in logs[-1][1]
    assert t.tick(2.0 + back + 0.1) == []                       # the Create's Seek Dock drives


def test_dock_on_the_tape_heading_docks_at_once_and_a_dock_told_again_while_turning_back_waits():
    t, _ = make()
    t.on_perceptions("line(center)", 0.0)
    t.on_action("drive(forward)", 0.0)
    t.on_perceptions("line(center) postPoint(t24,t23)", 0.4)
    t.on_action("drive(stop)", 0.4)
    t.tick(0.66)
    assert t.on_action("station(dock)", 1.0) == [STOP, Dock()]
    t2, _ = make()
    _arrive_and_turn_right_on_the_post(t2)
    t2.on_action("station(dock)", 2.0)
    assert t2.on_action("station(dock)", 2.5) == []             # no Dock() while still turning back
    assert t2.tick(3.01) == [STOP, Dock()]


def test_a_motion_request_while_turning_back_to_dock_takes_over_and_the_dock_request_fails():
    t, _ = make()
    _arrive_and_turn_right_on_the_post(t)
    t.take_answers()
    t.on_action("station(dock)", 2.0, request=7)
    assert t.on_action("drive(forward)", 2.3, request=8) == [Velocity(S.correct_linear, -S.correct_angular)]
    assert [(a.request, a.ok) for a in t.take_answers()] == [(7, False)]
    assert t.tick(3.1) != [STOP, Dock()]                        # no dock after all


def test_a_line_lost_just_after_it_went_off_to_one_side_is_looked_for_on_that_side():
    # tunnels mission 43: the line went off to the right at a sharp bend and was lost; the agent's
    # three drive(forward)s before its spiral went straight on, 5 cm off the tape
    t, _ = make()
    t.on_line("right", 0.0)
    assert t.on_action("drive(forward)", 0.0) == [Velocity(S.correct_linear, -S.correct_angular)]
    t.on_line("right", 0.1)
    t.on_line("right", 0.2)
    right = Velocity(S.recover_linear, -S.recover_angular)
    assert t.on_line("lost", 0.3) == [right]                    # during the drive under way
    assert t.tick(0.4) == [right]
    assert t.on_action("drive(forward)", 0.5) == [right]        # the agent's creep
    assert t.on_action("drive(forward)", 0.3 + S.recover_time + 0.01) == [Velocity(S.forward, 0.0)]
    t.on_line("left", 1.0)
    t.on_line("left", 1.2)
    t.on_line("lost", 1.3)
    assert t.on_action("drive(forward)", 1.4) == [Velocity(S.recover_linear, S.recover_angular)]


def test_a_line_lost_from_the_centre_or_just_after_a_blip_to_the_side_is_crept_on_straight():
    # from the centre: the tape's end under the bar, some centimetres short of a dead end's code; one
    # sample to the side: the tape across at a corner (analogue mission 70: the curve stopped the robot
    # 2 cm off post2's centre)
    t, _ = make()
    t.on_line("right", 0.0)
    t.on_line("center", 0.1)
    t.on_line("lost", 0.2)
    assert t.on_action("drive(forward)", 0.25) == [Velocity(S.forward, 0.0)]
    t2, _ = make()
    t2.on_line("center", 0.0)
    t2.on_action("drive(forward)", 0.0)
    assert t2.on_line("right", 0.1) == [Velocity(S.correct_linear, -S.correct_angular)]
    assert t2.on_line("lost", 0.2) == []                        # straight on, as the drive under way was
    assert t2.on_action("drive(forward)", 0.3) == [Velocity(S.forward, 0.0)]


def test_no_recovery_curve_toward_a_post_in_view_a_corner_is_crossed_straight_to_its_centre():
    # the line lost off to the side, then the code comes into view: the tape ended or turned at the
    # post, whose centre is straight on; a curve carried on to it cut the corner
    t, _ = make()
    t.on_perceptions("line(left)", 0.0)
    t.on_action("drive(forward)", 0.0)
    t.on_perceptions("line(left)", 0.1)
    t.on_perceptions("line(left)", 0.2)
    assert t.on_perceptions("line(lost)", 0.3) == [Velocity(S.recover_linear, S.recover_angular)]
    assert t.on_perceptions("line(lost) postPoint(post2,post1)", 0.4) == [Velocity(S.forward, 0.0)]
    assert t.tick(0.45) == [Velocity(S.forward, 0.0)]
    assert t.on_action("drive(forward)", 0.5) == [Velocity(S.forward, 0.0)]


def test_dock_after_a_turn_on_an_earlier_post_docks_at_once_on_the_tape_it_came_along():
    # analogue mission 80: the battery ran low at post3, the robot turned round there and drove to
    # the dock's post: the tape's heading is the one it came along last, not the one before the turn
    t, logs = make()
    t.on_perceptions("line(center)", 0.0)
    t.on_action("drive(forward)", 0.0)
    t.on_perceptions("line(center) postPoint(post3,post1)", 0.3)
    t.on_action("drive(stop)", 0.3)
    t.tick(0.56)
    t.on_action("turn(around)", 1.0)
    t.on_perceptions("line(left) postPoint(post3,post1)", 2.0)
    t.on_perceptions("line(center) postPoint(post3,post1)", 1.0 + S.turn_around_min_angle / S.turn_angular + 0.5)
    t.on_perceptions("line(center)", 7.0)
    t.tick(7.5)                                           # off the post on the new line: the turn is over
    assert not t.turning
    t.on_action("drive(forward)", 7.6)
    t.on_perceptions("line(center) postPoint(post5,post3)", 8.0)
    t.on_action("drive(stop)", 8.0)
    t.tick(8.3)
    assert t.on_action("station(dock)", 8.5) == [STOP, Dock()]
    assert not any("back to the tape" in m for _, m in logs)


def test_a_correction_under_way_on_arrival_keeps_to_the_line_until_the_robot_is_over_the_post():
    # tunnels mission 143, westward onto t25: the branch south lit the left diode, the agent sent
    # drive(left); the line then showed on the right with the code in view, and the drive(stop),
    # waiting for the drive under way, let it go on correcting left: stopped 16 degrees off the tape
    t, _ = make()
    t.on_perceptions("line(left)", 0.0)
    assert t.on_action("drive(left)", 0.0) == [Velocity(S.correct_linear, S.correct_angular)]
    t.on_perceptions("line(right) postPoint(t25,t26)", 0.1)          # arriving: the code in view
    assert t.on_action("drive(stop)", 0.1) == []                      # the drive ends over the post...
    assert t.on_perceptions("line(right) postPoint(t25,t26)", 0.15) == [Velocity(S.correct_linear, -S.correct_angular)]
    assert t.on_perceptions("line(center) postPoint(t25,t26)", 0.2) == [Velocity(S.forward, 0.0)]
    assert t.tick(0.1 + S.post_lead / S.forward) == [STOP]           # ...and no later
    # off a post, a drive(left) is the agent's to correct: it is not steered
    t2, _ = make()
    t2.on_action("drive(left)", 0.0)
    assert t2.on_line("right", 0.1) == []
