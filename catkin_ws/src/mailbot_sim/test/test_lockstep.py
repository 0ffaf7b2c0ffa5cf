"""The lockstep trial runner: the nodes' cores in one process under the simulated clock, no master."""
import dataclasses
import math

import pytest

from create_driver.driver import CreateDriver
from create_driver.odometry import Pose2D
from create_driver.virtual_create import LoopbackCreate
from mailbot_perception.battery import BadCharge, battery_message
from mailbot_perception.maps import default_map_path, load_map
from mailbot_perception.qr_camera import Decoded
from mailbot_perception.sensor_core import SensorCore
from mailbot_sim.faults import Faults, FaultInjector
from mailbot_sim.kinematics import Pose
from mailbot_sim.lockstep import Lockstep, TrialSpec, run_trial
from mailbot_sim.sim import SimConfig, Simulation

FIGURE6 = dict(battery=0.28, drain_factor=60.0, charge_factor=200.0)


def _outcome(r):
    """Everything a run decided, without the wall time it took."""
    d = dataclasses.asdict(r)
    d.pop("wall_time")
    return d


def test_the_same_seed_gives_the_same_run_bit_for_bit_and_another_seed_does_not():
    spec = TrialSpec(missions=(("post1", "post3"),), start="post2", battery=0.9, line_flicker=0.02, qr_miss=0.2,
                     wheel_slip=0.03, seed=5, sim_timeout=200.0)
    first, second = run_trial(spec), run_trial(spec)
    assert first.actions > 50 and first.frames > 100       # a real run, not an empty one
    assert _outcome(first) == _outcome(second)
    other = run_trial(dataclasses.replace(spec, seed=6))
    # the noise is drawn from the seed: a runner that ignored it would pass the first check trivially
    assert other.trace_digest != first.trace_digest


def test_figure_6_in_lockstep_tells_the_papers_story_with_every_frame_decoded():
    r = run_trial(TrialSpec(**FIGURE6))
    assert r.delivered, r.line()
    whats = [e.what for e in r.events]
    story = ["gotMail", "batteryLow", "docked", "undocked", "resumingMission", "delivered", "missionComplete"]
    assert [w for w in whats if w in story] == story, whats
    assert r.post_points[0] == "post1" and r.post_points[-1] == "post4" and "post5" in r.post_points
    assert r.charging_s > 5.0
    # 10 Hz frames over the whole run, each handed to the decoder (none skipped for speed)
    assert r.frames == pytest.approx(r.sim_time * 10, rel=0.05)
    assert r.wrong_deliveries == 0 and r.wall_collisions == 0


def test_a_mission_that_cannot_reach_its_receiver_ends_at_the_sim_timeout_not_delivered():
    # the camera is dark for the whole run: no post point is ever seen, so nothing can be collected
    r = run_trial(TrialSpec(missions=(("post1", "post3"),), start="post2", battery=0.9, sim_timeout=30.0,
                            faults=Faults(camera_blackout_at=0.0, camera_blackout_s=1e9)))
    assert not r.delivered and r.reason == "sim timeout"
    assert r.post_points == [] and r.sim_time == pytest.approx(30.0)


def test_the_driver_core_drives_the_loopback_create_and_survives_a_pulled_cable():
    now = [0.0]
    robot = LoopbackCreate(charge_ratio=0.6, auto_dock_s=None)
    driver = CreateDriver(robot.serial, clock=lambda: now[0])

    def run(seconds):
        for _ in range(int(round(seconds / 0.01))):
            now[0] = round(now[0] + 0.01, 9)
            robot.step(0.01)
            robot.service(now[0])
            driver.poll()
            if driver.connected and not driver.status().undocking:
                driver.set_velocity(0.2, 0.0)

    run(0.5)
    assert driver.connected and driver.latest is not None
    assert driver.latest.state.charge_ratio == pytest.approx(0.6, abs=1e-3)
    assert robot.wheel_speeds == (0.2, 0.2)
    assert driver.latest.odom.pose.x > 0.05
    robot.pull_link()
    run(0.5)
    assert not driver.connected and driver.disconnects == 1
    robot.restore_link()
    run(1.0)
    assert driver.connected and driver.connects == 2
    frames = driver.status().frames_received
    run(0.3)
    assert driver.status().frames_received > frames   # the stream was asked for again


class CountingDecoder:
    def __init__(self, text):
        self.text, self.calls = text, 0

    def decode(self, grey):
        self.calls += 1
        return Decoded(self.text, 0.1)


def test_sensor_core_decodes_each_frame_once_and_drops_stale_readings():
    logs = []
    decoder = CountingDecoder("post2")
    core = SensorCore(load_map(str(default_map_path())), decoder, line_timeout=0.5, frame_timeout=0.5,
                      log=lambda level, msg: logs.append((level, msg)))
    core.on_raw(bytes([1, 0, 1]), 0.0)
    core.on_frame(lambda: None, 0.0)
    first = core.tick(0.1)
    assert first.perceptions == "line(center) postPoint(post2,unknown)" and first.post_point == "postPoint(post2,unknown)"
    assert core.tick(0.2).post_point == "postPoint(post2,unknown)" and decoder.calls == 1   # the same frame
    core.on_frame(lambda: None, 0.25)
    core.tick(0.3)
    assert decoder.calls == 2
    out = core.tick(0.9)                 # the reading is 0.9 s old, the frame 0.65 s: neither is reported
    assert out.perceptions is None and out.post_point is None
    core.on_raw(bytes([1, 2, 1]), 1.0)   # not a reading: skipped and told once
    core.on_raw(bytes([1, 2, 1]), 1.1)
    assert sum(1 for level, m in logs if level == "warn" and "must be 0" in m) == 1


def test_a_code_that_marks_no_post_is_ignored_and_said_once():
    logs = []
    core = SensorCore(load_map(str(default_map_path())), CountingDecoder("nowhere"),
                      log=lambda level, msg: logs.append(msg))
    for t in (0.0, 0.1, 0.2):
        core.on_frame(lambda: None, t)
        assert core.tick(t).post_point is None
    assert sum("marks no post" in m for m in logs) == 1


def test_faults_act_only_within_their_windows():
    f = FaultInjector(Faults(camera_blackout_at=2.0, camera_blackout_s=1.0, stuck_channel=1, stuck_value=1,
                             stuck_at=5.0, stuck_s=0.5))
    assert [f.camera_gives_frame(t) for t in (1.9, 2.0, 2.9, 3.0)] == [True, False, False, True]
    assert f.line((1, 0, 1), 4.9) == (1, 0, 1)
    assert f.line((1, 0, 1), 5.2) == (1, 1, 1)
    assert f.line((1, 0, 1), 5.5) == (1, 0, 1)


def test_garbage_charges_come_only_below_the_threshold_and_the_translator_refuses_the_impossible_ones():
    f = FaultInjector(Faults(garbage_battery=1.0, garbage_below=0.35), seed=1)
    assert f.charge(0.8) == 0.8 and f.garbage_sent == 0
    values = [f.charge(0.3) for _ in range(50)]
    assert f.garbage_sent == 50 and len({str(v) for v in values}) >= 3
    for v in values:
        if not 0.0 <= v <= 1.0:      # nan fails both comparisons
            with pytest.raises(BadCharge):
                battery_message(v)


def test_wheel_slip_moves_the_body_away_from_what_the_encoders_count():
    m = load_map(str(default_map_path()))

    def drive(slip):
        robot = LoopbackCreate(auto_dock_s=None, pose=Pose2D(0.0, 0.0, 0.0))
        robot.execute(bytes([128]))                             # Start
        robot.execute(bytes([132]))                             # Full
        robot.execute(bytes([145, 0, 200, 0, 200]))             # Drive Direct 200 mm/s both
        sim = Simulation(m, robot, Pose(0.0, 0.0, 0.0), SimConfig(wheel_slip=slip, seed=2))
        for _ in range(300):
            sim.step(0.01)
        return sim.pose, robot.pose

    true_pose, odom = drive(0.0)
    assert true_pose.x == pytest.approx(0.6)                     # 3 s at 0.2 m/s
    assert math.hypot(true_pose.x - odom.x, true_pose.y - odom.y) < 1e-9
    true_pose, odom = drive(0.1)
    assert math.hypot(true_pose.x - odom.x, true_pose.y - odom.y) > 0.005


def test_an_unknown_perception_mode_is_refused():
    with pytest.raises(ValueError, match="perception must be"):
        Lockstep(TrialSpec(perception="psychic"))


def test_the_driver_undock_turn_of_pi_ends_turned_round_not_at_its_timeout():
    from create_driver.driver import DriverConfig
    now = [0.0]
    robot = LoopbackCreate(auto_dock_s=None, docked=True)
    driver = CreateDriver(robot.serial, DriverConfig(undock_turn_rad=3.14159), clock=lambda: now[0])
    for step in range(1200):
        now[0] = round(now[0] + 0.01, 9)
        robot.step(0.01)
        robot.service(now[0])
        driver.poll()
        if step == 20:
            driver.undock()
        if step > 20 and not driver.status().undocking:
            break
    assert not driver.status().undocking
    assert now[0] < 0.2 + 9.0                               # well before the 10 s undock timeout
    turned = abs(math.atan2(math.sin(robot.pose.theta), math.cos(robot.pose.theta)))
    assert turned == pytest.approx(math.pi, abs=0.1)


def test_a_line_that_cannot_be_found_ends_in_a_reported_failure_within_a_bounded_time():
    # started 60 cm off the tape: the search (lostLimit(150) plans, some 30 s) never meets it
    r = run_trial(TrialSpec(missions=(("post1", "post3"),), start="post2", battery=0.9, sim_timeout=300.0,
                            start_offset_m=0.6))
    assert not r.delivered and r.failed_reported == 1 and r.reason == "mission failed: lineLost", r.line()
    assert [e.what for e in r.events][-1] == "failed"
    assert r.sim_time < 60.0             # ended by the report, long before the sim timeout
    assert r.spiral_actions > 120        # after a real search


def test_garbage_battery_readings_below_a_third_never_make_a_battery_low_the_battery_did_not_have():
    # the true charge stays above the low threshold (0.25) for the whole short mission; the garbage
    # includes 0.0, which unfiltered would be a battery(low) and send the robot to the dock
    spec = TrialSpec(missions=(("post1", "post2"),), start="post1", battery=0.32, seed=3, sim_timeout=120.0,
                     faults=Faults(garbage_battery=0.3, garbage_below=0.35))
    lock = Lockstep(spec)
    r = lock.run()
    assert lock.faults.garbage_sent > 20 and lock.battery_dropped >= lock.faults.garbage_sent
    assert r.delivered, r.line()
    assert "batteryLow" not in [e.what for e in r.events] and "docked" not in [e.what for e in r.events]


def test_put_down_facing_away_the_robot_turns_toward_its_sender_and_u_turns_past_a_branch():
    # at post2 facing north (to post1), the sender post3 is east: the heading read from post2's code
    # makes it turn right there, not drive to post1 and back; from post3 back to post2 (branches to
    # post4 and post5 on both sides) turn(around) finds the way back, where turn(left) took post5
    r = run_trial(TrialSpec(missions=(("post3", "post2"),), start="post2", battery=0.9, sim_timeout=120.0))
    assert r.delivered, r.line()
    assert r.post_points == ["post2", "post3", "post2"], r.post_points
    assert r.spiral_searches == 0 and r.max_cross_track_m < 0.05


class _Recording(Lockstep):
    """Lockstep that notes when each postPoint was published and when the reasoner's queue got each message."""

    def __init__(self, spec):
        super().__init__(spec)
        self.published, self.queued = [], []
        self.tap = lambda topic, value: self.published.append((self.now, value)) if topic == "postPoint" else None
        put = self.queue.put
        self.queue.put = lambda text, source: self.queued.append((self.now, text)) or put(text, source)


def _delivery_delays(run, post):
    """Sim s from each publication of a postPoint on `post` to the reasoner's queue getting it (the first 20)."""
    sent = [t for t, text in run.published if text.startswith(f"postPoint({post},")][:20]
    got = [t for t, text in run.queued if f"postPoint({post}," in text][:20]
    assert len(sent) == len(got) == 20
    return [b - a for a, b in zip(sent, got)]


def test_latency_delivers_each_perception_that_late_and_zero_changes_nothing():
    prompt = _Recording(TrialSpec(**FIGURE6))
    r0 = prompt.run()
    assert _delivery_delays(prompt, "post2") == pytest.approx([0.0] * 20, abs=1e-9)
    assert r0.trace_digest == run_trial(TrialSpec(**FIGURE6, latency=0.0)).trace_digest
    loaded = _Recording(TrialSpec(**FIGURE6, latency=0.2))
    r = loaded.run()
    assert _delivery_delays(loaded, "post2") == pytest.approx([0.2] * 20, abs=1e-9)
    assert r.delivered and r.trace_digest != r0.trace_digest
    assert r.sim_time > r0.sim_time     # each stop and turn comes late: the mission takes longer
