"""Several robots in one simulated world: each its own Create 2, one clock, contacts counted."""
import pytest

from create_driver import oi
from create_driver.odometry import Pose2D
from create_driver.virtual_create import VirtualCreate
from mailbot_perception.maps import default_map_path, load_map
from mailbot_sim.fleet import ROBOT_DIAMETER, Contacts, FleetSimulation
from mailbot_sim.kinematics import Pose
from mailbot_sim.sim import SimConfig, Simulation
from mailbot_sim.world import World

MAP = load_map(default_map_path())


@pytest.fixture
def creates():
    made = []

    def make(start: Pose, charge: float = 0.8) -> VirtualCreate:
        vc = VirtualCreate(charge_ratio=charge, auto_dock_s=None, pose=Pose2D(start.x, start.y, start.yaw))
        made.append(vc)
        for cmd in (oi.start(), oi.full()):
            vc.execute(cmd)
        return vc
    yield make
    for vc in made:
        vc.close()


def _drive(vc: VirtualCreate, mm_s: int) -> None:
    vc.execute(oi.drive_direct(mm_s, mm_s))


def test_two_robots_driving_at_each_other_collide_once_per_contact(creates):
    world = World(MAP)
    a_start, b_start = world.start_pose("post1"), world.start_pose("post2")   # facing each other, 1.5 m apart
    a, b = creates(a_start), creates(b_start)
    logged = []
    fleet = FleetSimulation(MAP, [("mailbot1", a, a_start), ("mailbot2", b, b_start)], SimConfig(seed=4),
                            log=logged.append)
    assert fleet.contacts.count == 0
    _drive(a, 200)
    _drive(b, 200)
    new = []
    while not new:
        _, new = fleet.step(0.05)
        assert fleet.time < 10.0, "the robots never met"
    assert [(c.a, c.b) for c in new] == [("mailbot1", "mailbot2")]
    assert new[0].distance < ROBOT_DIAMETER
    # the contact goes on while they keep pushing: still one collision
    for _ in range(10):
        fleet.step(0.05)
    assert fleet.contacts.count == 1
    _drive(a, -200)
    _drive(b, -200)
    fleet.step(2.0)
    _drive(a, 200)
    _drive(b, 200)
    for _ in range(100):
        fleet.step(0.05)
    assert fleet.contacts.count == 2 and len(logged) == 2 and "mailbot1 and mailbot2 collided" in logged[0]


def test_each_robot_has_its_own_pose_battery_and_sensors(creates):
    world = World(MAP)
    starts = {"mailbot1": world.start_pose("post1"), "mailbot2": world.start_pose("post4")}
    a, b = creates(starts["mailbot1"], 0.9), creates(starts["mailbot2"], 0.3)
    fleet = FleetSimulation(MAP, [("mailbot1", a, starts["mailbot1"]), ("mailbot2", b, starts["mailbot2"])])
    _drive(a, 200)     # only mailbot1 moves
    seen = {"mailbot1": set(), "mailbot2": set()}
    for _ in range(40):
        samples, _ = fleet.step(0.05)
        for name, s in samples.items():
            if s.frame_post:
                seen[name].add(s.frame_post)
    poses = fleet.poses()
    assert poses["mailbot1"].y == pytest.approx(starts["mailbot1"].y - 0.4, abs=0.01)
    assert poses["mailbot2"] == starts["mailbot2"]
    assert a.charge_ratio < 0.9 and b.charge_ratio == pytest.approx(0.3, abs=0.01)
    assert seen == {"mailbot1": {"post1"}, "mailbot2": {"post4"}}
    assert fleet.time == pytest.approx(2.0)


def test_a_fleet_of_one_is_the_single_robot_simulation(creates):
    start = World(MAP).start_pose("post1")
    alone, in_fleet = creates(start), creates(start)
    config = SimConfig(seed=9, line_flicker=0.1, qr_miss=0.3)
    sim = Simulation(MAP, alone, start, config)
    fleet = FleetSimulation(MAP, [("mailbot1", in_fleet, start)], config)
    _drive(alone, 150)
    _drive(in_fleet, 150)
    for _ in range(60):
        s1 = sim.step(0.05)
        s2, _ = fleet.step(0.05)
        s2 = s2["mailbot1"]
        assert (s1.line, s1.frame_post) == (s2.line, s2.frame_post)
    assert fleet.sims["mailbot1"].pose == sim.pose and fleet.sims["mailbot1"].frames_missed == sim.frames_missed


def test_robots_started_on_top_of_each_other_are_a_collision_and_bad_fleets_are_refused(creates):
    start = World(MAP).start_pose("post1")
    a, b = creates(start), creates(start)
    fleet = FleetSimulation(MAP, [("mailbot1", a, start), ("mailbot2", b, start)], log=lambda m: None)
    assert fleet.contacts.count == 1
    with pytest.raises(ValueError, match="given twice"):
        FleetSimulation(MAP, [("mailbot1", a, start), ("mailbot1", b, start)])
    with pytest.raises(ValueError, match="at least one"):
        FleetSimulation(MAP, [])
    with pytest.raises(ValueError, match="diameter"):
        Contacts(0.0)


TUNNELS = load_map(str(default_map_path().parent / "tunnels.yaml"))


def test_the_robots_param_gives_each_robot_a_free_dock_first_then_other_posts():
    from mailbot_sim.fleet import parse_robots
    assert [(r.name, r.start) for r in parse_robots(3, TUNNELS)] == [
        ("mailbot1", "mailroom"), ("mailbot2", "t24"), ("mailbot3", "t46")]
    given = parse_robots(2, TUNNELS, starts=["t00"], batteries=[0.5, 0.6])
    assert [(r.start, r.battery) for r in given] == [("t00", 0.5), ("mailroom", 0.6)]
    mixed = parse_robots(["a", {"name": "b", "start": "mailroom", "docked": True}], TUNNELS, battery=0.7)
    assert [(r.name, r.start, r.battery, r.docked) for r in mixed] == [("a", "t24", 0.7, False),
                                                                      ("b", "mailroom", 0.7, True)]


@pytest.mark.parametrize("value, message", [
    (0, "at least 1"), ("three", "a count or a list"), ([{"name": "Robot"}], r"~robots\[0\]: name 'Robot'"),
    ([{"name": "a", "start": "nowhere"}], r"~robots\[0\] \(a\): start 'nowhere' is not a post"),
    ([{"name": "a", "battery": 1.5}], r"\(a\): battery must be a charge ratio"),
    (["a", "a"], "given twice"), ([{"name": "a", "start": "t00"}, {"name": "b", "start": "t00"}], "same post"),
    ([{"name": "a", "colour": "red"}], "unknown key 'colour'"), (["a", 7], r"~robots\[1\]: a robot is a name"),
])
def test_a_bad_robots_param_is_refused_naming_the_entry(value, message):
    from mailbot_sim.fleet import parse_robots
    with pytest.raises(ValueError, match=message):
        parse_robots(value, TUNNELS)
    with pytest.raises(ValueError, match="~starts names 2 robots but ~robots is 1"):
        parse_robots(1, TUNNELS, starts=["t00", "t01"])
