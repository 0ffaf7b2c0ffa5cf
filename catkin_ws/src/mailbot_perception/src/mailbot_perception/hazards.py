"""The Create's bumpers, cliff sensors and wheel drops as the agent's perceptions.

`obstacle(front|left|right)` from the contact bumpers and the light bumper, `cliff(left|front|right)`
from the four cliff sensors, `lifted` from the wheel drops. A lifted robot sees "cliffs" under all
four sensors; those are not reported, only `lifted`. The driver stops forward motion on all of
these by itself (create_driver.safety); the agent hears of them to decide what to do next.

Wheel drops come as create_autonomy's `wheeldrop` topic: an Empty message with every sensor update
while a wheel is down, nothing when none is. So "lifted" is counted in cliff updates: it holds
while a wheeldrop message came since the cliff update before the last. A cliff is reported once two
updates in a row show it: lifting the robot uncovers the cliff sensors in the same instant as the
wheels drop, and the news of the wheels may come a message later; a real edge stays under the
sensor (the driver has stopped forward motion) until the agent backs off. No rospy.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence, Tuple

from jasonpy import wire

# (left, front_left, center_left, center_right, front_right, right) light bumper -> side
LIGHT_SIDES = ("left", "front", "front", "front", "front", "right")
CLIFF_SIDES = ("left", "front", "front", "right")   # left, front left, front right, right


@dataclass(frozen=True)
class Contacts:
    """One bumper message's contact and light bits (ca_msgs/Bumper's booleans)."""
    left: bool = False
    right: bool = False
    light: Tuple[bool, bool, bool, bool, bool, bool] = (False,) * 6


def obstacle_sides(c: Contacts) -> Tuple[str, ...]:
    sides = set()
    if c.left and c.right:
        sides.add("front")
    elif c.left:
        sides.add("left")
    elif c.right:
        sides.add("right")
    sides.update(side for side, on in zip(LIGHT_SIDES, c.light) if on)
    return tuple(s for s in ("front", "left", "right") if s in sides)


def cliff_sides(cliffs: Sequence[bool]) -> Tuple[str, ...]:
    found = {side for side, on in zip(CLIFF_SIDES, cliffs) if on}
    return tuple(s for s in ("front", "left", "right") if s in found)


@dataclass
class HazardPercepts:
    """Keeps the latest bumper and wheel drop news; each cliff update gives one perception line."""
    contacts: Contacts = Contacts()
    _updates_since_wheeldrop: int = 2
    _previous_cliffs: Tuple[str, ...] = ()

    def on_bumper(self, contacts: Contacts) -> None:
        self.contacts = contacts

    def on_wheeldrop(self) -> None:
        self._updates_since_wheeldrop = 0

    @property
    def lifted(self) -> bool:
        return self._updates_since_wheeldrop < 2

    def on_cliff(self, cliffs: Sequence[bool]) -> str:
        """The perception line for this update ("" when all is clear)."""
        lifted = self.lifted
        self._updates_since_wheeldrop = min(self._updates_since_wheeldrop + 1, 2)
        sides, previous = cliff_sides(cliffs), self._previous_cliffs
        self._previous_cliffs = sides
        literals = [wire.literal("obstacle", side) for side in obstacle_sides(self.contacts)]
        if lifted:
            literals.append(wire.literal("lifted"))
        else:
            literals += [wire.literal("cliff", side) for side in sides if side in previous]
        return wire.line(literals)
