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
    t.on_line("left", 1.0)                               # found (left side), then lost again
    t.on_line("lost", 1.1)
    again = t.on_action("drive(spiral)", 1.2)[0]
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
    assert t.on_action("station(dock)", 0.3) == []
    assert t.on_action("setDestination(post4)", 0.35) == [SetDestination("post4")]  # no conflict
    assert t.tick(0.4) == [Velocity(0.0, S.turn_angular)]
    t.on_line("center", 1.1)
    t.tick(1.1 + S.turn_exit_time + 0.01)
    summary = logs[-1][1]
    assert "drive(stop) x2" in summary and "drive(forward) x1" in summary and "station(dock) x1" in summary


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
