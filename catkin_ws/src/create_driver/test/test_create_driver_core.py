"""The rospy-free driver core against a virtual Create 2 over a real pty: start-up, drive, faults.

The driver's timers (command latch, reconnect backoff) run on an injected clock that the test
moves, so they are checked exactly; the robot and the serial line are real and run in real time,
waited for with generous timeouts.
"""
import threading
import time

import pytest
import serial

from create_driver import oi
from create_driver.driver import CreateDriver, DriverConfig
from create_driver.oi import OIMode
from create_driver.virtual_create import VirtualCreate
from mailbot_common.polling import wait_for


class Clock:
    """The driver's clock, moved by the test."""

    def __init__(self, t=100.0):
        self.t = t

    def __call__(self):
        return self.t


class Running:
    """The driver polled on its own thread, as the node does."""

    def __init__(self, robot, clock=time.monotonic, **config):
        self.robot = robot
        self.updates = []
        self.polls = 0
        self.opens = 0
        self.driver = CreateDriver(self._open, DriverConfig(**config), clock=clock)
        self._stop = False
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _open(self):
        self.opens += 1
        return serial.Serial(self.robot.port, 115200, timeout=0.02)

    def _loop(self):
        while not self._stop:
            self.updates += self.driver.poll()
            self.polls += 1
            if not self.driver.connected:
                time.sleep(0.01)

    def polled(self):
        """Returns once a whole poll() has run after the call (so it saw the clock as it is now)."""
        n = self.polls
        assert wait(lambda: self.polls >= n + 2, 10), "the driver's thread stopped polling"

    def close(self):
        self._stop = True
        self._thread.join(2)
        self.driver.close()


def wait(predicate, timeout=10.0):
    return wait_for(predicate, timeout, period=0.01)


@pytest.fixture
def robot():
    vc = VirtualCreate(charge_ratio=0.6).start()
    yield vc
    vc.close()


@pytest.fixture
def run(robot):
    runs = []

    def make(**config):
        r = Running(robot, **config)
        runs.append(r)
        return r
    yield make
    for r in runs:
        r.close()


def test_startup_sends_start_full_stream_and_decodes(robot, run):
    r = run()
    assert wait(lambda: len(r.updates) > 5)
    first = [c.data for c in robot.commands[:3]]
    assert first == [oi.start(), oi.full(), oi.stream(r.driver.config.stream_ids)]
    state = r.updates[-1].state
    assert state.mode == OIMode.FULL
    assert state.charge == pytest.approx(robot.battery_charge / 1000, abs=0.002)
    assert state.capacity == pytest.approx(2.696)
    assert state.charge_ratio == pytest.approx(0.6, abs=0.01)
    assert state.current < 0 and 13 < state.voltage < 17


def test_velocity_drives_then_latch_stops(robot, run):
    clock = Clock()
    r = run(clock=clock, latch_cmd_duration=0.2)
    assert wait(lambda: r.updates)
    r.driver.set_velocity(0.2, 0.0)                       # at driver time 100.0
    assert robot.wait_until(lambda v: v.requested_wheel_speeds == (200, 200), timeout=10.0)
    # however long it takes in real time, the wheels turn while the latch has not run out
    assert robot.wait_until(lambda v: v.pose.x > 0.03, timeout=10.0)
    clock.t = 100.19
    r.polled()
    assert oi.drive_direct(0, 0) not in r.driver.sent and robot.requested_wheel_speeds == (200, 200)
    clock.t = 100.21                                      # no new cmd_vel for longer than the latch
    r.polled()
    assert r.driver.sent[-1] == oi.drive_direct(0, 0)
    assert robot.wait_until(lambda v: v.requested_wheel_speeds == (0, 0), timeout=10.0)
    stopped_at = robot.pose.x
    assert wait(lambda: r.updates[-1].odom.pose.x == pytest.approx(stopped_at, abs=0.002))


def test_stalled_stream_is_rerequested(robot, run):
    r = run(stream_timeout=0.3)
    assert wait(lambda: len(r.updates) > 3)
    robot.stall_stream()
    n = robot.stream_requests
    assert robot.wait_until(lambda v: v.stream_requests > n, timeout=10.0)
    count = len(r.updates)
    assert wait(lambda: len(r.updates) > count + 5)
    assert r.driver.status().stream_rerequests >= 1


def test_pulled_link_reconnects_with_backoff(robot, run):
    clock = Clock()
    r = run(clock=clock, reconnect_min=0.1, reconnect_max=0.4)
    assert wait(lambda: len(r.updates) > 3)
    assert r.opens == 1
    robot.pull_link()
    assert wait(lambda: not r.driver.connected)           # lost at driver time 100.0
    # the first attempt 0.1 s after the loss, then 0.2 and 0.4 (the cap) after each failed one
    for t, opens in ((100.09, 1), (100.11, 2), (100.30, 2), (100.32, 3), (100.71, 3), (100.73, 4),
                     (101.12, 4), (101.14, 5), (101.53, 5)):
        clock.t = t
        r.polled()
        assert r.opens == opens, (t, r.opens)
    status = r.driver.status()
    assert not status.connected and "cannot open port" in status.last_error
    robot.restore_link()
    clock.t = 101.55
    assert wait(lambda: r.driver.connected)
    assert r.opens == 6
    count = len(r.updates)
    assert wait(lambda: len(r.updates) > count + 5)
    status = r.driver.status()
    assert status.connects == 2 and status.disconnects == 1


def test_noise_and_corruption_are_counted_and_survived(robot, run):
    r = run()
    assert wait(lambda: len(r.updates) > 3)
    robot.corrupt_frames(10)
    robot.inject_noise(300)
    assert wait(lambda: (lambda s: s.checksum_errors + s.malformed_frames >= 10 and s.dropped_bytes >= 250)(
        r.driver.status())), r.driver.status()
    count = len(r.updates)
    assert wait(lambda: len(r.updates) > count + 5)
    assert all(u.state.capacity == pytest.approx(2.696) for u in r.updates)   # no wrong frame got through


def test_dock_then_undock_maneuver(robot, run):
    r = run(undock_backoff_m=0.1, undock_speed=0.2, undock_turn_rad=1.0, undock_turn_speed=1.0)
    assert wait(lambda: r.updates)
    r.driver.dock()
    assert robot.wait_until(lambda v: v.docked and v.mode == OIMode.PASSIVE, timeout=10.0)
    assert wait(lambda: r.updates[-1].state.home_base and r.updates[-1].state.charging_state == 2)
    mark = len(robot.commands)
    r.driver.undock()
    assert robot.wait_until(lambda v: not v.docked, timeout=10.0)
    assert wait(lambda: not r.driver.status().undocking, timeout=15.0)
    # the stop is written as the maneuver ends; the robot reads it a moment later
    assert robot.wait_until(lambda v: v.commands[-1].data == oi.drive_direct(0, 0), timeout=10.0)
    cmds = [c.data for c in robot.commands[mark:]]
    assert cmds[0] == oi.full() and cmds[1] == oi.drive_direct(-200, -200)
    wheel = 1.0 * 0.235 / 2 * 1000
    assert oi.drive_direct(wheel, -wheel) in cmds and cmds[-1] == oi.drive_direct(0, 0)
    assert robot.mode == OIMode.FULL
    pose = r.updates[-1].odom.pose
    # the turn ends at the first frame past 1 rad; the robot turns on (1 rad/s) until the stop lands
    assert pose.x < -0.09 and 1.0 <= pose.theta < 1.6


# ---------------------------------------------------------------- safety stop, battery, recovery, BRC

def counter(driver, name):
    return dict(driver.status().safety_counters)[name]


@pytest.mark.parametrize("hazard, trigger, clear", [
    ("cliff_front_left", lambda v: v.set_cliff(front_left=True), lambda v: v.set_cliff()),
    ("wheeldrop_left", lambda v: setattr(v, "wheeldrop", True), lambda v: setattr(v, "wheeldrop", False)),
    ("bump_right", lambda v: v.set_bump(right=True), lambda v: v.set_bump()),
    ("light_center_right", lambda v: setattr(v, "light_bumper", 0b001000), lambda v: setattr(v, "light_bumper", 0)),
])
def test_hazard_stops_forward_motion_at_once_but_lets_it_reverse_and_turn(robot, run, hazard, trigger, clear):
    clock = Clock()                                       # the latch never runs out on its own
    logged = []
    r = run(clock=clock)
    r.driver._log = logged.append
    assert wait(lambda: r.updates)
    r.driver.set_velocity(0.2, 0.0)
    assert robot.wait_until(lambda v: v.requested_wheel_speeds == (200, 200))
    trigger(robot)
    # no new cmd_vel: the driver stops the wheels by itself, on the frame that shows the hazard
    assert robot.wait_until(lambda v: v.requested_wheel_speeds == (0, 0))
    # the "check robot" light is on while it stops, after the stop on the line
    assert wait(lambda: r.driver.sent[-2:] == [oi.drive_direct(0, 0), oi.leds(oi.LED_CHECK_ROBOT, 0, 0)])
    assert any(hazard in m and "safety stop" in m for m in logged), logged
    r.driver.set_velocity(0.3, 0.0)                       # whatever cmd_vel says
    r.polled()
    assert robot.requested_wheel_speeds == (0, 0)
    r.driver.set_velocity(-0.1, 0.0)
    assert robot.wait_until(lambda v: v.requested_wheel_speeds == (-100, -100))
    r.driver.set_velocity(0.0, 1.0)
    assert robot.wait_until(lambda v: v.requested_wheel_speeds == (-118, 118))
    clear(robot)
    assert wait(lambda: r.driver.status().hazards == "none")
    assert any("cleared: " + hazard in m for m in logged), logged
    assert robot.wait_until(lambda v: v.commands_with(oi.Opcode.LEDS)[-1].data == oi.leds(0, 0, 0))
    r.driver.set_velocity(0.2, 0.0)
    assert robot.wait_until(lambda v: v.requested_wheel_speeds == (200, 200))
    assert counter(r.driver, hazard + " events") == 1
    # the 0.2 m/s one stopped at the onset and the 0.3 m/s one; reversing and turning were not blocked
    assert counter(r.driver, "forward commands blocked") == 2


def test_lifted_robot_reports_both_wheel_drops_and_all_cliffs(robot, run):
    r = run()
    assert wait(lambda: r.updates)
    robot.set_lifted(True)
    assert wait(lambda: r.updates[-1].state.lifted and all(r.updates[-1].state.cliffs))
    assert set(r.driver.status().hazards.split(", ")) == {
        "wheeldrop_left", "wheeldrop_right", "cliff_left", "cliff_front_left", "cliff_front_right", "cliff_right"}
    robot.set_lifted(False)
    assert wait(lambda: not r.updates[-1].state.lifted and r.driver.status().hazards == "none")


def test_impossible_battery_readings_are_dropped_and_the_last_good_one_published(robot, run):
    r = run()
    assert wait(lambda: len(r.updates) > 3)
    good = r.updates[-1].state.charge_mah
    robot.battery_override = (3000, 2696)                 # above capacity
    assert wait(lambda: r.driver.status().battery_dropped > 10)
    robot.battery_override = (50, 2696)                   # a one-frame jump no charger makes
    assert wait(lambda: "jump" in r.driver.status().battery_last_reason)
    robot.battery_override = None
    n = len(r.updates)
    assert wait(lambda: len(r.updates) > n + 5)
    assert all(u.battery_valid and abs(u.state.charge_mah - good) <= 2 for u in r.updates)
    assert all(u.state.capacity_mah == 2696 for u in r.updates)


def test_hung_oi_is_recovered_by_reinitialising_it(robot, run):
    logged = []
    r = run(stream_timeout=0.3)
    r.driver._log = logged.append
    assert wait(lambda: len(r.updates) > 3)
    robot.hang_oi()                                       # a Stream request alone is ignored now
    n = len(robot.commands_with(oi.Opcode.START))
    assert robot.wait_until(lambda v: len(v.commands_with(oi.Opcode.START)) > n)
    count = len(r.updates)
    assert wait(lambda: len(r.updates) > count + 5)
    s = r.driver.status()
    assert s.stream_rerequests >= 1 and s.oi_reinits == 1 and s.port_reopens == 0 and r.opens == 1
    steps = [m for m in logged if "recovery step" in m]
    assert "step 1: re-request stream" in steps[0] and "step 2: re-initialise OI" in steps[1]


def test_wedged_link_is_recovered_by_reopening_the_port(robot, run):
    logged = []
    r = run(stream_timeout=0.3)
    r.driver._log = logged.append
    assert wait(lambda: len(r.updates) > 3)
    robot.wedge_link()                                    # open but dead; a new line behind the path
    assert wait(lambda: r.opens == 2)
    count = len(r.updates)
    assert wait(lambda: len(r.updates) > count + 5)
    s = r.driver.status()
    assert (s.stream_rerequests, s.oi_reinits, s.port_reopens) == (1, 1, 1), s
    assert [m.split(": ", 1)[1] for m in logged if "recovery step" in m] == [
        "re-request stream", "re-initialise OI", "reopen port"]


def test_sleeping_robot_is_woken_through_the_brc_gpio(robot, run, tmp_path):
    value = tmp_path / "value"
    value.write_text("1\n")
    robot.brc_path = str(value)
    r = run(stream_timeout=0.3, brc_gpio=str(value))
    assert wait(lambda: len(r.updates) > 3)
    pulses = r.driver.status().brc_pulses                 # the first keep-awake pulse at start-up
    assert pulses == 1
    assert wait(lambda: value.read_text() == "1\n", 5.0)
    robot.sleep()
    assert robot.wait_until(lambda v: not v.asleep)       # only BRC wakes it: the driver pulsed it
    count = len(r.updates)
    assert wait(lambda: len(r.updates) > count + 5)
    s = r.driver.status()
    assert s.brc_pulses == pulses + 1 and s.oi_reinits == 1 and s.port_reopens == 0
    assert r.updates[-1].state.mode == OIMode.FULL


def test_undock_reports_done(robot, run):
    r = run(undock_backoff_m=0.05, undock_speed=0.2, undock_turn_rad=0.5, undock_turn_speed=1.0)
    assert wait(lambda: r.updates)
    r.driver.dock()
    assert robot.wait_until(lambda v: v.docked, timeout=10.0)
    assert r.driver.pop_events() == []
    r.driver.undock()
    assert wait(lambda: r.driver.status().undocks_completed == 1, timeout=15.0)
    events = r.driver.pop_events()
    assert [e.kind for e in events] == ["undocked"]
    assert r.driver.pop_events() == []


def test_undock_that_cannot_finish_reports_failure(robot, run):
    r = run(undock_backoff_m=5.0, undock_speed=0.2, undock_timeout=0.5)
    assert wait(lambda: r.updates)
    r.driver.undock()
    assert wait(lambda: r.driver.status().undocks_timed_out == 1)
    assert [e.kind for e in r.driver.pop_events()] == ["undock_failed"]
    assert robot.wait_until(lambda v: v.requested_wheel_speeds == (0, 0))


def test_leds_set_while_docked_are_sent_again_once_in_full_mode(robot, run):
    r = run(undock_backoff_m=0.05, undock_speed=0.2, undock_turn_rad=0.3)
    assert wait(lambda: r.updates)
    r.driver.dock()
    assert robot.wait_until(lambda v: v.docked and v.mode == OIMode.PASSIVE)
    r.driver.set_leds(power_color=200, power_intensity=255)   # Passive: the real Create ignores it
    assert robot.wait_until(lambda v: v.commands_with(oi.Opcode.LEDS))
    mark = len(robot.commands)
    r.driver.undock()
    assert robot.wait_until(lambda v: [c.data for c in v.commands[mark:mark + 3]] == [
        oi.full(), oi.drive_direct(-200, -200), oi.leds(0, 200, 255)])
