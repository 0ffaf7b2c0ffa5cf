"""The simulated tunnels' hazards: an obstacle on the tape, a cliff edge, a lift, as the Create's
sensors report them, and what a bad `~hazards` entry is told."""
import math

import pytest

from create_driver import oi
from create_driver.oi import OIMode
from create_driver.virtual_create import VirtualCreate
from create_driver.odometry import Pose2D
from mailbot_perception.maps import default_map_path, load_map
from mailbot_sim.hazards import HazardError, parse_hazards
from mailbot_sim.kinematics import Pose
from mailbot_sim.sim import Simulation

MAP = load_map(default_map_path())
# post3 (1.5, 1.5) -> post4 (1.5, 0): heading -y
DOWN = -math.pi / 2


def test_obstacle_ahead_lights_the_front_sectors_then_bumps_both_sides():
    h = parse_hazards([{"kind": "obstacle", "between": ["post3", "post4"], "at": 0.5, "radius": 0.1}], MAP)
    far = h.sense(Pose(1.5, 1.5, DOWN), 0.0)
    assert far.light_bits == 0 and not far.bump_left
    near = h.sense(Pose(1.5, 0.75 + 0.1 + 0.17 + 0.06, DOWN), 1.0)
    assert near.light_bits & 0b001100 and not (near.bump_left or near.bump_right)
    assert all(0 < near.light_signals[i] < 4095 for i in (2, 3))
    touching = h.sense(Pose(1.5, 0.75 + 0.27, DOWN), 2.0)
    assert touching.bump_left and touching.bump_right
    assert h.blocks(Pose(1.5, 0.75 + 0.2, DOWN), 2.0) and not h.blocks(Pose(1.5, 1.2, DOWN), 2.0)


def test_obstacle_to_the_left_lights_the_left_sectors_only():
    h = parse_hazards([{"kind": "obstacle", "x": 1.5 + 0.3, "y": 1.0, "radius": 0.05}], MAP)
    s = h.sense(Pose(1.5, 1.0, DOWN), 0.0)           # heading -y: +x is on the robot's left
    assert s.light_bits == 0b000001 and not s.bump_left


def test_a_person_leaves_some_seconds_after_being_seen_a_cart_stays():
    h = parse_hazards([{"kind": "obstacle", "between": ["post3", "post4"], "at": 0.5, "stays": 5},
                       {"kind": "obstacle", "x": 0.0, "y": 2.25}], MAP)
    person, cart = h.obstacles
    assert person.present(100.0)                     # not seen yet: still there
    h.sense(Pose(1.5, 0.75 + 0.4, DOWN), 10.0)
    assert person.first_sensed == 10.0 and person.present(14.9) and not person.present(15.0)
    assert cart.present(1e6)


def test_cliff_edge_shows_under_the_front_sensors_first():
    h = parse_hazards([{"kind": "cliff", "between": ["post3", "post4"], "at": 0.5, "depth": 0.4, "width": 1.0}], MAP)
    assert h.sense(Pose(1.5, 1.3, DOWN), 0.0).cliffs == (False,) * 4
    front = h.sense(Pose(1.5, 0.95 + 0.14, DOWN), 0.0).cliffs  # the edge at y = 0.95
    assert front == (False, True, True, False)
    assert all(h.sense(Pose(1.5, 0.75, DOWN), 0.0).cliffs)


def test_lift_by_place_lasts_its_seconds_and_reports_wheel_drops_and_cliffs():
    h = parse_hazards([{"kind": "lift", "between": ["post3", "post4"], "at": 0.5, "lasts": 2}], MAP)
    assert not h.sense(Pose(1.5, 1.2, DOWN), 0.0).lifted
    s = h.sense(Pose(1.5, 0.75, DOWN), 3.0)
    assert s.lifted and s.cliffs == (True,) * 4
    assert h.sense(Pose(1.5, 0.75, DOWN), 4.9).lifted and not h.sense(Pose(1.5, 0.75, DOWN), 5.0).lifted
    assert not h.sense(Pose(1.5, 0.75, DOWN), 20.0).lifted     # once only


@pytest.mark.parametrize("entries, message", [
    ({"kind": "obstacle"}, "~hazards must be a list"),
    ([{"kind": "wall"}], "~hazards[0]: needs kind: obstacle, cliff or lift"),
    ([{"kind": "obstacle", "x": 1, "y": 1, "colour": "red"}], "~hazards[0] (obstacle): unknown key(s) colour"),
    ([{"kind": "obstacle"}], "~hazards[0] (obstacle): needs a place"),
    ([{"kind": "cliff", "between": ["post1", "post9"]}], "'post9' is not a post of map 'analogue'"),
    ([{"kind": "cliff", "between": ["post1", "post4"]}], "no edge post1 - post4"),
    ([{"kind": "obstacle", "between": ["post1", "post2"], "at": 1.5}], "at must be in 0..1"),
    ([{"kind": "obstacle", "x": 1, "y": 1, "radius": -1}], "radius must be positive"),
    ([{"kind": "lift", "lasts": 2}], "needs either a place"),
    ([{}, {"kind": "obstacle", "x": "a", "y": 1}], "~hazards[0]"),
    ([{"kind": "obstacle", "x": 1, "y": 1}, {"kind": "obstacle", "x": "a", "y": 1}],
     "~hazards[1] (obstacle): x must be a finite number"),
])
def test_bad_entries_are_refused_with_where_and_why(entries, message):
    with pytest.raises(HazardError, match=message.replace("(", r"\(").replace(")", r"\)")
                       .replace("[", r"\[").replace("]", r"\]").replace(".", r"\.")):
        parse_hazards(entries, MAP)


def test_simulated_robot_reports_the_obstacle_in_its_packets_and_cannot_drive_through():
    hazards = parse_hazards([{"kind": "obstacle", "between": ["post3", "post4"], "at": 0.5, "radius": 0.1}], MAP)
    vc = VirtualCreate(auto_dock_s=None, pose=Pose2D(1.5, 1.3, DOWN))
    try:
        sim = Simulation(MAP, vc, Pose(1.5, 1.3, DOWN), hazards=hazards)
        vc.execute(oi.start())
        vc.execute(oi.full())
        vc.execute(oi.drive_direct(200, 200))         # nobody stops it: Full mode has no safety of its own
        light_seen = bump_seen = False
        for _ in range(300):                          # 3 s at 0.2 m/s: 0.6 m, through the obstacle if it could
            sim.step(0.01)
            values = vc.sensor_values()
            light_seen |= bool(values[45] & 0b001100) and not values[7]
            bump_seen |= values[7] & (oi.BUMP_LEFT | oi.BUMP_RIGHT) == (oi.BUMP_LEFT | oi.BUMP_RIGHT)
        assert light_seen and bump_seen
        assert sim.pose.y > 0.75 + 0.1 + 0.17 - 0.01  # stopped at the person, not through them
        assert vc.mode == OIMode.FULL
    finally:
        vc.close()


def test_forward_commands_reaching_the_wheels_over_a_cliff_are_counted():
    hazards = parse_hazards([{"kind": "cliff", "between": ["post3", "post4"], "at": 0.5}], MAP)
    vc = VirtualCreate(auto_dock_s=None)
    try:
        sim = Simulation(MAP, vc, Pose(1.5, 1.2, DOWN), hazards=hazards)
        vc.execute(oi.start())
        vc.execute(oi.full())
        vc.execute(oi.drive_direct(200, 200))
        for _ in range(200):
            sim.step(0.01)
        assert any(vc.cliffs)
        vc.execute(oi.drive_direct(100, 100))         # no driver has shown its safety stop yet
        assert vc.forward_commands_over_cliff == 0
        vc.execute(oi.leds(oi.LED_CHECK_ROBOT, 0, 255))   # the driver's safety stop light
        vc.execute(oi.drive_direct(100, 100))
        vc.execute(oi.drive_direct(-100, -100))       # backing off is not forward
        assert vc.forward_commands_over_cliff == 1
        vc.execute(oi.leds(0, 0, 255))
        vc.execute(oi.drive_direct(100, 100))
        assert vc.forward_commands_over_cliff == 1
    finally:
        vc.close()
