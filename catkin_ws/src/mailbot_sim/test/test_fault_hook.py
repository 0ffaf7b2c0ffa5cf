"""The sim's mid-mission fault requests (sim/fault): parsed strictly, started and ended in sim time."""
import pytest

from mailbot_sim.fault_hook import FaultRequest, FaultRequestError, FaultSchedule, parse_fault_request


def test_a_request_is_parsed():
    assert parse_fault_request("{kind: cable, lasts: 3}") == FaultRequest("cable", 3.0)
    assert parse_fault_request("kind: camera\nlasts: 0.5") == FaultRequest("camera", 0.5)


@pytest.mark.parametrize("text, says", [
    ("[cable, 3]", "expected a mapping"),
    ("{kind: wheel, lasts: 3}", "kind 'wheel' is not one of cable, camera"),
    ("{kind: cable}", "lasts must be a positive number"),
    ("{kind: cable, lasts: -1}", "lasts must be a positive number"),
    ("{kind: cable, lasts: .nan}", "lasts must be a positive number"),
    ("{kind: cable, lasts: true}", "lasts must be a positive number"),
    ("{kind: cable, lasts: 3, at: 2}", "unknown key 'at'"),
    ("{kind: [", "not YAML"),
])
def test_a_bad_request_is_refused_saying_why(text, says):
    with pytest.raises(FaultRequestError, match=says.replace("(", r"\(").replace("[", r"\[")):
        parse_fault_request(text)


def test_the_cable_is_pulled_once_and_plugged_back_once_when_its_time_is_up():
    s = FaultSchedule()
    assert s.changes(9.9) == []
    s.start(FaultRequest("cable", 3.0), now=10.0)
    seen = [(t, s.changes(t)) for t in (10.0, 11.0, 12.99, 13.0, 14.0)]
    assert seen == [(10.0, [("cable", True)]), (11.0, []), (12.99, []), (13.0, [("cable", False)]), (14.0, [])]


def test_the_camera_gives_no_frame_while_it_is_gone_and_frames_again_after():
    s = FaultSchedule()
    s.start(FaultRequest("camera", 5.0), now=2.0)
    assert [s.camera_gives_frame(t) for t in (1.9, 2.0, 6.9, 7.0)] == [True, False, False, True]
    assert s.changes(2.0) == [("camera", True)] and s.changes(7.0) == [("camera", False)]


def test_a_second_request_of_the_same_kind_extends_the_first():
    s = FaultSchedule()
    s.start(FaultRequest("cable", 3.0), now=0.0)
    assert s.changes(0.0) == [("cable", True)]
    s.start(FaultRequest("cable", 3.0), now=2.0)
    assert s.changes(3.5) == [] and s.changes(5.0) == [("cable", False)]
