"""The driver's pure rules without a robot: the safety gate, the battery sanity filter, the BRC line."""
import pytest

from create_driver.battery_sanity import BatterySanity
from create_driver.brc import BrcLine
from create_driver.safety import HAZARDS, SafetyStop, hazards_of


def test_hazards_of_reads_packet_bits_and_light_mask():
    assert hazards_of(0, (False,) * 4, 0) == frozenset()
    assert hazards_of(0x01 | 0x08, (False, True, False, False), 0) == {"bump_right", "wheeldrop_left",
                                                                        "cliff_front_left"}
    assert hazards_of(0, (False,) * 4, 0b100001) == {"light_left", "light_right"}
    # the side light bumpers masked off (a wall alongside the tape): only the front ones count
    assert hazards_of(0, (False,) * 4, 0b100001, light_mask=0b011110) == frozenset()
    assert hazards_of(0, (False,) * 4, 0b000100, light_mask=0b011110) == {"light_center_left"}


def test_gate_removes_forward_motion_only_while_a_hazard_is_active():
    s = SafetyStop()
    assert s.gate(200, 200) == (200, 200)
    s.observe(frozenset({"cliff_front_left"}))
    assert s.gate(200, 200) == (0, 0)
    assert s.gate(100, 300) == (-100, 100)           # the turn is kept, the forward part taken
    assert s.gate(-100, -100) == (-100, -100)         # reversing away is allowed
    assert s.gate(-118, 118) == (-118, 118)           # turning in place is allowed
    assert s.blocked_commands == 2
    s.observe(frozenset())
    assert s.gate(200, 200) == (200, 200)


def test_onsets_are_counted_once_per_event():
    s = SafetyStop()
    for hazards in ({"bump_left"}, {"bump_left"}, {"bump_left", "cliff_right"}, set(), {"bump_left"}):
        s.observe(frozenset(hazards))
    assert s.onsets["bump_left"] == 2 and s.onsets["cliff_right"] == 1
    names = [name for name, _ in s.counters()]
    assert all(f"{h} events" in names for h in HAZARDS) and "forward commands blocked" in names


def test_battery_sanity_drops_impossible_readings_and_keeps_the_good_one():
    b = BatterySanity()
    assert b.accept(1600, 2696, 0.0)
    assert not b.accept(3000, 2696, 0.015) and "above capacity" in b.last_reason
    assert not b.accept(65500, 2696, 0.03) and "negative" in b.last_reason
    assert not b.accept(100, 2696, 0.045) and "jump" in b.last_reason
    assert not b.accept(1600, 0, 0.06) and "capacity" in b.last_reason
    assert b.dropped == 4 and b.good.charge_mah == 1600
    # a real discharge, however long the gap between readings, is believable
    assert b.accept(1590, 2696, 10.0) and b.good.charge_mah == 1590


def test_battery_sanity_takes_a_new_value_that_holds_steady():
    b = BatterySanity(settle_frames=5)
    assert b.accept(1600, 2696, 0.0)
    results = [b.accept(2600, 2696, 0.015 * (i + 1)) for i in range(5)]
    assert results == [False] * 4 + [True]        # a swapped battery, believed once it holds
    assert b.good.charge_mah == 2600 and b.dropped == 4


def test_battery_sanity_never_settles_on_flicker():
    b = BatterySanity(settle_frames=3)
    assert b.accept(1600, 2696, 0.0)
    for i, charge in enumerate([100, 2600, 100, 2600, 100, 2600]):
        assert not b.accept(charge, 2696, 0.015 * (i + 1))
    assert b.good.charge_mah == 1600


def test_brc_pulses_low_then_high_and_keeps_the_robot_awake(tmp_path):
    value = tmp_path / "value"
    value.write_text("1\n")
    line = BrcLine(value, pulse_s=1.0, keepalive_s=60.0)
    line.pulse(100.0)
    assert value.read_text() == "0\n"
    line.tick(100.5)
    assert value.read_text() == "0\n"
    line.tick(101.0)
    assert value.read_text() == "1\n"
    line.tick(159.9)
    assert value.read_text() == "1\n" and line.pulses == 1
    line.tick(160.0)                                  # a minute after the last pulse: the next one
    assert value.read_text() == "0\n" and line.pulses == 2
    line.release()
    assert value.read_text() == "1\n"


def test_brc_on_a_path_that_cannot_be_written_logs_and_goes_on(tmp_path):
    logged = []
    line = BrcLine(tmp_path / "no" / "such" / "gpio", log=logged.append)
    line.pulse(0.0)
    line.tick(2.0)
    assert line.pulses == 0 and line.write_errors == 2
    assert logged and "no/such/gpio" in logged[0] and "cannot write 0" in logged[0]


@pytest.mark.parametrize("bad", [-1, 70000])
def test_battery_sanity_refuses_out_of_range_capacity(bad):
    b = BatterySanity()
    assert not b.accept(100, bad, 0.0)
    assert b.good is None


def test_a_flickering_light_bumper_is_counted_every_time_but_logged_at_most_ten_times_a_second():
    from create_driver import oi
    from create_driver.driver import CreateDriver, SensorState

    t = [0.0]
    logged = []
    d = CreateDriver(lambda: None, clock=lambda: t[0], log=logged.append)
    frames = [oi.StreamFrame({45: 0b000100 if i % 2 == 0 else 0, 26: 2696, 25: 1000}) for i in range(40)]
    for frame in frames:                 # 40 changes within the same second
        d._on_hazards(SensorState.from_frame(frame, t[0]))
    assert d.safety.onsets["light_center_left"] == 20 and len(logged) == 10
    t[0] = 1.5
    d._on_hazards(SensorState.from_frame(frames[0], t[0]))
    assert len(logged) == 11 and "(30 changes not logged before this)" in logged[-1]
