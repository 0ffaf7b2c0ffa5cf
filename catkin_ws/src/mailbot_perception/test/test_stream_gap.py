"""GapWatch: a steady stream says nothing; the first message after a pause says how long it was."""
from mailbot_perception.stream_gap import GapWatch


def test_only_the_message_that_ends_a_gap_is_reported_with_its_length():
    watch = GapWatch("battery/charge_ratio", limit_s=2.0)
    said = [watch.arrived(t) for t in (0.0, 0.1, 0.2, 3.5, 3.6, 5.7)]
    assert said[:3] == [None, None, None] and said[4] is None
    assert said[3] == "battery/charge_ratio: no message handled for 3.3 s (node stopped or starved); going on"
    assert said[5] is not None and "2.1 s" in said[5]
    assert watch.gaps == 2
