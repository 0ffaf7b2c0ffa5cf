"""What the robot shows people around it: the power LED's colour follows the battery, and a short
song plays when it arrives to collect mail and when it delivers it.

The songs are cued by the agent's own progress broadcasts (`mailUpdate(gotMail, Post)`,
`mailUpdate(delivered, Post)`, asl/mailbot.asl), read from its outbox, so the agent program needs
no action of its own for them. Pure Python, no rospy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple

from jasonpy import MessageError, Struct, parse_message


@dataclass(frozen=True)
class Song:
    number: int                         # the Create's song slot, 0..4
    notes: Tuple[int, ...]              # MIDI notes
    durations: Tuple[float, ...]        # seconds

# Rising for "I have your mail", falling to a low close for "here it is".
COLLECT = Song(0, (72, 76, 79), (0.15, 0.15, 0.3))
DELIVER = Song(1, (79, 76, 72, 67), (0.15, 0.15, 0.15, 0.4))
SONGS = {"gotMail": COLLECT, "delivered": DELIVER}


def power_led(ratio: float) -> Optional[Tuple[int, int]]:
    """(colour, intensity) for a charge ratio: green (0) full to red (255) empty; None if no ratio."""
    if not (isinstance(ratio, (int, float)) and math.isfinite(ratio) and 0.0 <= ratio <= 1.0):
        return None
    return int(round((1.0 - ratio) * 255)), 255


def song_for(outbox_text: str) -> Optional[Song]:
    """The song an outbox message cues, if any; a message that does not parse cues none."""
    try:
        content = parse_message(outbox_text).content
    except MessageError:
        return None
    if type(content) is Struct and content.functor == "mailUpdate" and content.args:
        return SONGS.get(str(content.args[0]))
    return None


@dataclass
class PowerLed:
    """Sends the LED only when its colour changes (the ratio comes at 10 Hz)."""
    shown: Optional[Tuple[int, int]] = None

    def on_ratio(self, ratio: float) -> Optional[Tuple[int, int]]:
        led = power_led(ratio)
        if led is None or led == self.shown:
            return None
        self.shown = led
        return led
