"""The rospy-free driver core against a virtual Create 2 over a real pty: start-up, drive, faults."""
import threading
import time

import pytest
import serial

from create_driver import oi
from create_driver.driver import CreateDriver, DriverConfig
from create_driver.oi import OIMode, Opcode
from create_driver.virtual_create import VirtualCreate
from mailbot_common.polling import wait_for


class Running:
    """The driver polled on its own thread, as the node does."""

    def __init__(self, robot, **config):
        self.robot = robot
        self.updates = []
        self.driver = CreateDriver(lambda: serial.Serial(robot.port, 115200, timeout=0.02),
                                   DriverConfig(**config))
        self._stop = False
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _loop(self):
        while not self._stop:
            self.updates += self.driver.poll()
            if not self.driver.connected:
                time.sleep(0.01)

    def close(self):
        self._stop = True
        self._thread.join(2)
        self.driver.close()


def wait(predicate, timeout=5.0):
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
    r = run(latch_cmd_duration=0.2)
    assert wait(lambda: r.updates)
    r.driver.set_velocity(0.2, 0.0)
    assert robot.wait_until(lambda v: v.requested_wheel_speeds == (200, 200))
    t0 = time.monotonic()
    assert robot.wait_until(lambda v: v.requested_wheel_speeds == (0, 0), timeout=2.0)
    stopped_after = time.monotonic() - t0
    assert 0.15 < stopped_after < 1.0
    x = r.updates[-1].odom.pose.x
    assert 0.02 < x < 0.12 and abs(robot.pose.x - x) < 0.02


def test_stalled_stream_is_rerequested(robot, run):
    r = run(stream_timeout=0.3)
    assert wait(lambda: len(r.updates) > 3)
    robot.stall_stream()
    n = robot.stream_requests
    assert robot.wait_until(lambda v: v.stream_requests > n, timeout=2.0)
    count = len(r.updates)
    assert wait(lambda: len(r.updates) > count + 5)
    assert r.driver.status().stream_rerequests >= 1


def test_pulled_link_reconnects_with_backoff(robot, run):
    r = run(reconnect_min=0.1, reconnect_max=0.4)
    assert wait(lambda: len(r.updates) > 3)
    robot.pull_link()
    assert wait(lambda: not r.driver.connected, 2.0)
    time.sleep(1.0)                                  # a few failed attempts
    status = r.driver.status()
    assert not status.connected and "port" in status.last_error
    robot.restore_link()
    assert wait(lambda: r.driver.connected, 2.0)
    count = len(r.updates)
    assert wait(lambda: len(r.updates) > count + 5)
    status = r.driver.status()
    assert status.connects == 2 and status.disconnects == 1


def test_noise_and_corruption_are_counted_and_survived(robot, run):
    r = run()
    assert wait(lambda: len(r.updates) > 3)
    robot.corrupt_frames(10)
    robot.inject_noise(300)
    time.sleep(0.4)
    s = r.driver.status()
    assert s.checksum_errors + s.malformed_frames >= 10 and s.dropped_bytes >= 250
    count = len(r.updates)
    assert wait(lambda: len(r.updates) > count + 5)
    assert all(u.state.capacity == pytest.approx(2.696) for u in r.updates)   # no wrong frame got through


def test_dock_then_undock_maneuver(robot, run):
    r = run(undock_backoff_m=0.1, undock_speed=0.2, undock_turn_rad=1.0, undock_turn_speed=2.0)
    assert wait(lambda: r.updates)
    r.driver.dock()
    assert robot.wait_until(lambda v: v.docked and v.mode == OIMode.PASSIVE, timeout=3.0)
    assert wait(lambda: r.updates[-1].state.home_base and r.updates[-1].state.charging_state == 2)
    mark = len(robot.commands)
    r.driver.undock()
    assert robot.wait_until(lambda v: not v.docked, timeout=3.0)
    assert wait(lambda: not r.driver.status().undocking, timeout=5.0)
    cmds = [c.data for c in robot.commands[mark:]]
    assert cmds[0] == oi.full() and cmds[1] == oi.drive_direct(-200, -200)
    wheel = 2.0 * 0.235 / 2 * 1000
    assert oi.drive_direct(wheel, -wheel) in cmds and cmds[-1] == oi.drive_direct(0, 0)
    assert robot.mode == OIMode.FULL
    pose = r.updates[-1].odom.pose
    assert pose.x < -0.09 and 1.0 <= pose.theta < 1.3
