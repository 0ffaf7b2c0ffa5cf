"""The virtual Create 2 over a real pseudo-terminal, talked to with pyserial as the driver does.

Timing (a frame every 15 ms, encoders from wheel speed x time) is checked on a robot that is not
started: the test calls its `service(now)` and `step(dt)` with a clock of its own, so the counts are
exact however slow the machine. The started robot (its real-time thread) is checked on events,
with real time only as a causal bound and as generous timeouts.
"""
import time

import pytest
import serial

from create_driver import oi
from create_driver.odometry import M_PER_COUNT
from create_driver.oi import ChargingState, OIMode, Opcode
from create_driver.virtual_create import VirtualCreate

IDS = [7, 21, 22, 23, 25, 26, 34, 35, 43, 44]


@pytest.fixture
def robot():
    vc = VirtualCreate(charge_ratio=0.5).start()
    try:
        yield vc
    finally:
        vc.close()


@pytest.fixture
def link(robot):
    # a read waits up to 1 s for bytes that must come: a loaded machine may be slow to send them
    port = serial.Serial(robot.port, 115200, timeout=1.0)
    try:
        yield port
    finally:
        port.close()


@pytest.fixture
def manual():
    """A robot whose time is the test's: no thread; `serve` and `step` move it on."""
    vc = VirtualCreate(charge_ratio=0.5)
    port = serial.Serial(vc.port, 115200, timeout=1.0)
    try:
        yield vc, port
    finally:
        port.close()
        vc.close()


def serve(vc, until, now=0.0, timeout=10.0):
    """service(now) until the robot has read what the test wrote (the pty may hand it over late)."""
    deadline = time.monotonic() + timeout
    while not until(vc):
        assert time.monotonic() < deadline, "the robot never read the command"
        vc.service(now)
        time.sleep(0.001)


def read_until(port, done, timeout=10.0, ids=IDS, dec=None):
    """Frames decoded until done(frames, decoder) (asserted within the timeout)."""
    dec = dec or oi.StreamDecoder(ids)
    frames = []
    deadline = time.monotonic() + timeout
    while not done(frames, dec):
        assert time.monotonic() < deadline, f"{len(frames)} frames, {dec.stats}"
        frames += dec.feed(port.read(max(1, port.in_waiting)))
    return frames, dec


def test_start_full_and_drive_direct_set_mode_and_wheels(robot, link):
    link.write(oi.start())
    assert robot.wait_until(lambda r: r.mode == OIMode.PASSIVE)
    link.write(oi.drive_direct(100, 100))           # ignored in Passive, as on the robot
    link.write(oi.full() + oi.drive_direct(right_mm_s=150, left_mm_s=-50))
    assert robot.wait_until(lambda r: r.requested_wheel_speeds == (-50, 150))
    assert robot.mode == OIMode.FULL
    assert robot.wheel_speeds == (-0.05, 0.15)
    assert [c.data for c in robot.commands_with(Opcode.DRIVE_DIRECT)][-1] == bytes([145, 0, 150, 255, 206])


def test_stream_frames_are_sent_every_15_ms_of_robot_time_with_good_checksums(manual):
    vc, link = manual
    link.write(oi.start() + oi.stream(IDS))
    serve(vc, lambda v: v.stream_ids == tuple(IDS))          # at t = 0: next frame due at 15 ms
    first = vc.frames_sent
    for ms in range(1, 608):                                  # 0.001 .. 0.607 s: frames at 15, 30, ... 600 ms
        vc.service(ms / 1000.0)
    assert vc.frames_sent - first == 40
    for ms in range(10000, 10015):                            # 9.4 s late: one catch-up frame at most,
        vc.service(ms / 1000.0)                               # not the 626 missed ones
    assert 41 <= vc.frames_sent - first <= 42
    late = vc.frames_sent
    for ms in range(10015, 10315):                            # then one per 15 ms again
        vc.service(ms / 1000.0)
    assert vc.frames_sent - late == 20
    frames, dec = read_until(link, lambda f, d: len(f) >= vc.frames_sent)
    assert len(frames) == vc.frames_sent and dec.stats.checksum_errors == 0
    assert frames[-1][35] == OIMode.PASSIVE and frames[-1][26] == 2696 and frames[-1][25] == 1348


def test_started_robot_streams_in_real_time_never_faster(robot, link):
    t0 = time.monotonic()
    link.write(oi.start() + oi.stream(IDS))
    frames, dec = read_until(link, lambda f, d: len(f) >= 20)
    elapsed = time.monotonic() - t0
    # causal: a frame per 15 ms at most, however the thread was scheduled
    assert len(frames) <= elapsed / oi.STREAM_PERIOD_S + 2, (len(frames), elapsed)
    assert dec.stats.checksum_errors == 0 and frames[-1][35] == OIMode.PASSIVE


def test_encoders_count_the_commanded_motion(manual):
    vc, link = manual
    link.write(oi.start() + oi.full() + oi.stream(IDS))
    serve(vc, lambda v: v.mode == OIMode.FULL and v.stream_ids == tuple(IDS))
    l0 = vc.encoder_counts[0]
    link.write(oi.drive_direct(200, 200))
    serve(vc, lambda v: v.requested_wheel_speeds == (200, 200))
    for _ in range(50):
        vc.step(0.01)                                        # 0.5 s at 0.2 m/s
    link.write(oi.drive_direct(0, 0))
    serve(vc, lambda v: v.requested_wheel_speeds == (0, 0))
    vc.step(0.5)                                             # stopped: no more counts
    counts = vc.encoder_counts[0]
    assert ((counts - l0) % 65536) * M_PER_COUNT == pytest.approx(0.1, abs=M_PER_COUNT)
    assert vc.pose.x == pytest.approx(0.1, abs=1e-6) and vc.pose.y == pytest.approx(0.0, abs=1e-9)
    vc.service(1.0)                                          # and the count goes out on the wire
    frames, _ = read_until(link, lambda f, d: f and f[-1][43] == counts)
    assert frames[-1][44] == vc.encoder_counts[1]


def test_sensors_and_query_list_answer_without_header(robot, link):
    link.write(oi.start())
    robot.wait_until(lambda r: r.mode == OIMode.PASSIVE)
    link.write(oi.sensors(35))
    assert link.read(1) == bytes([OIMode.PASSIVE])
    link.write(oi.query_list([26, 35]))
    assert link.read(3) == (2696).to_bytes(2, "big") + bytes([1])
    link.write(oi.sensors(3))                       # group 3: 10 bytes
    assert len(link.read(10)) == 10


def test_battery_drains_moving_and_charges_only_docked_in_passive():
    vc = VirtualCreate(charge_ratio=0.5)
    try:
        vc.execute(oi.start()); vc.execute(oi.full())
        vc.execute(oi.drive_direct(300, 300))
        before = vc.battery_charge
        vc.step(60.0)
        moving_drain = before - vc.battery_charge
        vc.execute(oi.drive_direct(0, 0))
        before = vc.battery_charge
        vc.step(60.0)
        idle_drain = before - vc.battery_charge
        assert moving_drain > 2 * idle_drain > 0
        vc.set_docked(True)                          # docked, but in Full mode: no charging
        assert vc.charging_state == ChargingState.NOT_CHARGING
        before = vc.battery_charge
        vc.step(60.0)
        assert vc.battery_charge < before
        vc.execute(oi.start())                      # Passive on the dock: charges
        assert vc.charging_state == ChargingState.FULL_CHARGING
        before = vc.battery_charge
        vc.step(60.0)
        assert vc.battery_charge - before == pytest.approx(1500 / 60, rel=0.01)
        assert vc.sensor_values()[23] == 1500 and vc.sensor_values()[34] == oi.SOURCE_HOME_BASE
        vc.set_charge_ratio(0.99)
        assert vc.charging_state == ChargingState.TRICKLE
    finally:
        vc.close()


def test_safe_mode_on_the_dock_falls_back_to_passive():
    vc = VirtualCreate(docked=True)
    try:
        vc.execute(oi.start()); vc.execute(oi.safe())
        assert vc.mode == OIMode.PASSIVE
    finally:
        vc.close()


def test_seek_dock_goes_passive_and_auto_docks(robot, link):
    link.write(oi.start() + oi.full() + oi.drive_direct(100, 100))
    assert robot.wait_until(lambda r: r.requested_wheel_speeds == (100, 100))
    link.write(oi.seek_dock())
    assert robot.wait_until(lambda r: r.mode == OIMode.PASSIVE)
    assert robot.seeking_dock and robot.wheel_speeds == (0.0, 0.0)
    assert robot.wait_until(lambda r: r.docked, timeout=3.0)
    assert robot.charging_state == ChargingState.FULL_CHARGING
    # backing off the contacts undocks it
    link.write(oi.full() + oi.drive_direct(-200, -200))
    assert robot.wait_until(lambda r: not r.docked, timeout=2.0)


def test_injected_noise_and_corruption_show_up_on_the_wire(robot, link):
    link.write(oi.start() + oi.stream(IDS))
    read_until(link, lambda f, d: len(f) >= 3)
    robot.corrupt_frames(5)
    robot.inject_noise(200)
    frames, dec = read_until(link, lambda f, d: d.stats.checksum_errors + d.stats.malformed_frames >= 5
                             and len(f) >= 15)           # and the good frames still come through
    assert dec.stats.dropped_bytes >= 150


def test_stall_stops_frames_until_stream_is_requested_again(manual):
    vc, link = manual
    link.write(oi.start() + oi.stream(IDS))
    serve(vc, lambda v: v.stream_ids == tuple(IDS))
    vc.service(0.015)
    sent = vc.frames_sent
    assert sent >= 1
    vc.stall_stream()
    for k in range(2, 40):                                   # over half a second of robot time: silence
        vc.service(0.015 * k)
    assert vc.frames_sent == sent
    link.write(oi.stream(IDS))
    serve(vc, lambda v: v.stream_ids == tuple(IDS), now=0.6)
    for k in range(1, 9):
        vc.service(0.6 + 0.015 * k)
    assert vc.frames_sent - sent >= 8
    frames, _ = read_until(link, lambda f, d: len(f) >= vc.frames_sent)
    assert len(frames) == vc.frames_sent


def test_pulled_link_makes_the_port_vanish_and_restore_brings_it_back(robot, link):
    link.write(oi.start() + oi.full() + oi.stream(IDS))
    read_until(link, lambda f, d: f and f[-1][35] == OIMode.FULL)
    robot.pull_link()
    with pytest.raises(serial.SerialException):
        for _ in range(20):
            link.read(max(1, link.in_waiting))
    with pytest.raises(serial.SerialException):
        serial.Serial(robot.port, 115200, timeout=0.05)
    robot.restore_link()
    again = serial.Serial(robot.port, 115200, timeout=1.0)
    try:
        frames, _ = read_until(again, lambda f, d: len(f) >= 8)   # the robot kept streaming,
        assert frames[-1][35] == OIMode.FULL                       # in Full mode
    finally:
        again.close()


def test_drive_radius_converts_to_wheel_speeds():
    vc = VirtualCreate()
    try:
        vc.execute(oi.start()); vc.execute(oi.full())
        vc.execute(oi.drive(-200, 500))
        left, right = vc.requested_wheel_speeds
        assert left == round(-200 * (500 - 117.5) / 500) and right == round(-200 * (500 + 117.5) / 500)
        vc.execute(oi.drive(100, oi.RADIUS_TURN_CW))
        assert vc.requested_wheel_speeds == (100, -100)
    finally:
        vc.close()
