"""The robot's lights and songs for people: power LED colour from the battery, songs from the outbox."""
import math

import pytest

from mailbot_actions.signals import COLLECT, DELIVER, PowerLed, power_led, song_for
from mailbot_actions.translation import Translator, Velocity


@pytest.mark.parametrize("ratio, led", [(1.0, (0, 255)), (0.0, (255, 255)), (0.5, (128, 255)),
                                        (math.nan, None), (-0.1, None), (1.5, None)])
def test_power_led_goes_from_green_to_red(ratio, led):
    assert power_led(ratio) == led


def test_power_led_is_sent_only_when_its_colour_changes():
    p = PowerLed()
    assert p.on_ratio(0.8) == (51, 255)
    assert p.on_ratio(0.8001) is None
    assert p.on_ratio(0.6) == (102, 255)
    assert p.on_ratio(math.nan) is None and p.shown == (102, 255)


def test_songs_are_cued_by_arrival_to_collect_and_by_delivery():
    assert song_for("<mid1,0,tell,BROADCAST,mailUpdate(gotMail,post1)>") == COLLECT
    assert song_for("<mid2,0,tell,BROADCAST,mailUpdate(delivered,post4)>") == DELIVER
    assert song_for("<mid3,0,tell,BROADCAST,mailUpdate(docked,post5)>") is None
    assert song_for("<mid4,0,tell,BROADCAST,goTo(arrived,post1)>") is None
    assert song_for("not a message") is None
    assert COLLECT.number != DELIVER.number
    assert all(len(s.notes) == len(s.durations) <= 16 for s in (COLLECT, DELIVER))


def test_drive_backward_backs_off_slowly_then_stops():
    t = Translator()
    assert t.on_action("drive(backward)", 0.0) == [Velocity(-0.1, 0.0)]
    assert t.tick(0.4) == [Velocity(-0.1, 0.0)]
    assert t.tick(0.6) == [Velocity(0.0, 0.0)]
