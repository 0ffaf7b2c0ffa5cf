"""Diff-drive integration, and the simulator driving a VirtualCreate commanded with real OI bytes on its pty."""
import math

import pytest
import serial

from create_driver import oi
from create_driver.virtual_create import VirtualCreate
from mailbot_perception.maps import default_map_path, load_map
from mailbot_sim.kinematics import AXLE_M, Pose, body_twist, integrate, map_to_odom, wrap
from mailbot_sim.sim import SimConfig, Simulation, next_tick
from mailbot_sim.world import CENTER


def test_straight_line():
    p = integrate(Pose(1.0, 2.0, math.pi / 2), 0.2, 0.2, 2.0)
    assert (p.x, p.y, p.yaw) == pytest.approx((1.0, 2.4, math.pi / 2))


def test_spin_in_place_keeps_position():
    # opposite wheels at v turn at 2v/axle
    p = integrate(Pose(0.0, 0.0, 0.0), -0.1, 0.1, 1.0)
    assert (p.x, p.y) == pytest.approx((0.0, 0.0), abs=1e-12)
    assert p.yaw == pytest.approx(0.2 / AXLE_M)


def test_quarter_circle_arc_lands_on_the_circle():
    v, r = 0.2, 0.5
    w = v / r
    left, right = v - w * AXLE_M / 2, v + w * AXLE_M / 2
    p = integrate(Pose(0.0, 0.0, 0.0), left, right, (math.pi / 2) / w)
    assert (p.x, p.y, p.yaw) == pytest.approx((r, r, math.pi / 2))


def test_subdividing_time_gives_the_same_pose():
    once = integrate(Pose(0.3, -0.2, 1.0), 0.15, 0.27, 3.0)
    p = Pose(0.3, -0.2, 1.0)
    for _ in range(300):
        p = integrate(p, 0.15, 0.27, 0.01)
    assert (p.x, p.y, p.yaw) == pytest.approx((once.x, once.y, once.yaw), abs=1e-9)


@pytest.mark.parametrize("tick", [0.01, 0.02, 0.03, 0.07])
def test_a_period_keeps_its_rate_when_ticks_do_not_divide_it(tick):
    # the sim node's tf (50 ms) at x10 ticks every 20 ms: scheduling from the tick gave 60 ms
    scheduled, t, samples = 0.0, 0.0, 0
    for _ in range(round(60.0 / tick)):
        t += tick
        if t + 1e-9 >= scheduled:
            samples += 1
            scheduled = next_tick(scheduled, 0.05, t)
    expected = 60.0 / max(0.05, tick)   # a tick longer than the period gives one sample per tick
    assert abs(samples - expected) <= 1


def test_body_twist_and_wrap():
    assert body_twist(0.1, 0.3) == pytest.approx((0.2, 0.2 / AXLE_M))
    assert wrap(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap(-math.pi) == pytest.approx(math.pi)


def test_map_to_odom_composed_with_odom_gives_the_true_pose():
    true, odom = Pose(1.5, 2.7, -1.2), Pose(0.4, -0.3, 0.5)
    m = map_to_odom(true, odom)
    composed = Pose(m.x + math.cos(m.yaw) * odom.x - math.sin(m.yaw) * odom.y,
                    m.y + math.sin(m.yaw) * odom.x + math.cos(m.yaw) * odom.y, wrap(m.yaw + odom.yaw))
    assert (composed.x, composed.y, composed.yaw) == pytest.approx((true.x, true.y, true.yaw))
    assert map_to_odom(true, Pose(0.0, 0.0, 0.0)) == true


@pytest.fixture
def robot():
    vc = VirtualCreate(charge_ratio=0.5, auto_dock_s=None)
    port = serial.Serial(vc.port, 115200, timeout=0.5)
    yield vc, port
    port.close()
    vc.close()


def _send(vc, port, data: bytes) -> None:
    port.write(data)
    port.flush()
    for _ in range(200):          # the bytes cross the pty asynchronously; service until executed
        before = len(vc.commands)
        vc.service()
        if len(vc.commands) > before and vc.commands[-1].data == data:
            return
    raise AssertionError(f"VirtualCreate never executed {data!r}")


def test_open_loop_drive_from_post1_reaches_post2(robot):
    vc, port = robot
    m = load_map(default_map_path())
    sim = Simulation(m, vc, _start(m, "post1"), SimConfig(seed=3))
    _send(vc, port, oi.start())
    _send(vc, port, oi.full())
    _send(vc, port, oi.drive_direct(200, 200))
    seen_posts, readings, at_corner = [], set(), []
    bar = sim.config.line.ahead
    while sim.time < 1.5 / 0.2 - 1e-9:
        out = sim.step(0.05)
        if out.line is not None:
            if sim.pose.y > 1.5 + bar + 0.02:
                readings.add(out.line)
            else:
                at_corner.append(out.line)
        if out.frame_post:
            seen_posts.append(out.frame_post)
    _send(vc, port, oi.drive_direct(0, 0))
    assert sim.pose.x == pytest.approx(0.0, abs=1e-6)
    assert sim.pose.y == pytest.approx(1.5, abs=0.01)
    assert readings == {CENTER}
    # the bar passes post2's corner (tape turning east, to the robot's left), then runs off the end
    assert (0, 0, 1) in at_corner and at_corner[-1] == (1, 1, 1)
    assert seen_posts[0] == "post1" and seen_posts[-1] == "post2"
    assert set(seen_posts) == {"post1", "post2"}
    assert sim.distance == pytest.approx(1.5, abs=0.01)
    x_before = sim.pose
    sim.step(1.0)
    assert sim.pose == x_before                         # stopped means stopped
    assert vc.charge_ratio < 0.5                        # driving drained the battery


def test_wheels_do_not_turn_in_passive_mode(robot):
    vc, port = robot
    m = load_map(default_map_path())
    sim = Simulation(m, vc, _start(m, "post1"))
    _send(vc, port, oi.start())
    _send(vc, port, oi.drive_direct(200, 200))          # ignored in Passive, as on the robot
    sim.step(2.0)
    assert (sim.pose.x, sim.pose.y) == (0.0, 3.0)


def test_turn_in_place_at_a_junction_finds_the_crossing_tape(robot):
    # robot on post3 heading east (towards no tape): spinning left must bring the post5 branch
    # under the bar; it reads center when the bar lies along it
    vc, port = robot
    m = load_map(default_map_path())
    sim = Simulation(m, vc, Pose(1.5, 1.5, 0.0), SimConfig(line_period=0.01))
    _send(vc, port, oi.start())
    _send(vc, port, oi.full())
    _send(vc, port, oi.drive_direct(60, -60))           # right wheel forward: counter-clockwise
    for _ in range(400):
        out = sim.step(0.01)
        if out.line == CENTER:
            break
    assert out.line == CENTER
    assert sim.pose.yaw == pytest.approx(math.pi / 2, abs=0.2)   # facing north, along post3-post5


def test_seek_dock_near_the_dock_docks_and_charges_and_driving_off_undocks(robot):
    vc, port = robot
    m = load_map(default_map_path())
    sim = Simulation(m, vc, Pose(1.5, 2.9, math.pi / 2), SimConfig(dock_time=1.0))
    _send(vc, port, oi.start())
    _send(vc, port, oi.seek_dock())
    sim.step(0.5)
    assert not vc.docked
    out = sim.step(0.6)
    assert vc.docked and out.docked_changed
    before = vc.charge_ratio
    sim.step(10.0)
    assert vc.charge_ratio > before                     # docked + Passive: charging
    _send(vc, port, oi.full())
    _send(vc, port, oi.drive_direct(-100, -100))
    sim.step(1.0)
    assert not vc.docked


def test_seek_dock_far_from_the_dock_never_docks(robot):
    vc, port = robot
    m = load_map(default_map_path())
    sim = Simulation(m, vc, _start(m, "post1"))
    _send(vc, port, oi.start())
    _send(vc, port, oi.seek_dock())
    sim.step(5.0)
    assert vc.seeking_dock and not vc.docked


def test_same_seed_same_noisy_samples(robot):
    vc, _ = robot
    m = load_map(default_map_path())
    runs = []
    for _ in range(2):
        sim = Simulation(m, vc, _start(m, "post1"), SimConfig(seed=11, line_flicker=0.2, qr_miss=0.5))
        runs.append([(o.line, o.frame_post) for o in (sim.step(0.05) for _ in range(100))])
    assert runs[0] == runs[1]
    flickered = [line for line, _ in runs[0] if line is not None and line != CENTER]
    assert 0 < len(flickered) < 60
    assert any(post is None for _, post in runs[0]) and any(post == "post1" for _, post in runs[0])


def _start(m, name):
    from mailbot_sim.world import World
    return World(m).start_pose(name)


def test_odom_alignment_follows_the_offset_without_the_jitter_of_a_lagging_odometry():
    import math as _m
    from mailbot_sim.kinematics import OdomAlignment, Pose as _P, map_to_odom as _m2o
    offset = _P(1.5, 3.0, -_m.pi / 2)       # where odom's origin is in the map
    align = OdomAlignment(smoothing=0.05)
    path_exact, path_smooth = 0.0, 0.0
    prev_exact = prev_smooth = None
    for i in range(400):                    # driving +x in odom at 0.2 m/s, odometry 0-45 ms late
        t = i * 0.05
        odom = _P(0.2 * t, 0.0, 0.0)
        lag = 0.045 * (i % 2)
        ox, oy = 0.2 * (t + lag), 0.0        # the true pose, in odom coordinates, a little ahead
        c, s = _m.cos(offset.yaw), _m.sin(offset.yaw)
        true = _P(offset.x + c * ox - s * oy, offset.y + s * ox + c * oy, offset.yaw)
        exact, smooth = _m2o(true, odom), align.update(true, odom)
        if prev_exact is not None:
            path_exact += _m.dist((exact.x, exact.y), (prev_exact.x, prev_exact.y))
            path_smooth += _m.dist((smooth.x, smooth.y), (prev_smooth.x, prev_smooth.y))
        prev_exact, prev_smooth = exact, smooth
    assert path_exact > 3.0                 # the raw offset wanders metres in total
    assert path_smooth < 0.3                # the smoothed one barely moves
    assert abs(smooth.x - offset.x) < 0.02 and abs(smooth.y - offset.y) < 0.02 and abs(smooth.yaw - offset.yaw) < 1e-6
