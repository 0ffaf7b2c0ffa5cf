"""The driver's own safety stop: no forward motion while a cliff, a wheel drop or a bump is seen.

The Create's Safe mode stops the wheels on a cliff or wheel drop by itself, but the driver runs it
in Full mode (Safe mode falls back to Passive on the dock and refuses to back off it), so the rule
lives here, below the agent and whatever publishes cmd_vel. Only the forward component of a
command is removed: reversing away from the hazard and turning in place stay allowed, which is
what a robot facing a stair edge or a person needs to get out. Pure Python, no serial, no rospy.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, FrozenSet, List, Tuple

from create_driver import oi

# Hazard names, as counted in diagnostics and logged.
CLIFF_SIDES = ("left", "front_left", "front_right", "right")
CLIFF_HAZARDS = tuple("cliff_" + side for side in CLIFF_SIDES)
WHEELDROP_HAZARDS = ("wheeldrop_left", "wheeldrop_right")
BUMP_HAZARDS = ("bump_left", "bump_right")
LIGHT_BUMP_HAZARDS = tuple("light_" + name for name in oi.LIGHT_BUMPER_BITS)
HAZARDS = CLIFF_HAZARDS + WHEELDROP_HAZARDS + BUMP_HAZARDS + LIGHT_BUMP_HAZARDS

ALL_LIGHT_BITS = 0x3F


def hazards_of(bumps_wheeldrops: int, cliffs: Tuple[bool, bool, bool, bool], light_bumper: int,
               light_mask: int = ALL_LIGHT_BITS) -> FrozenSet[str]:
    """The hazards one sensor frame shows (packet 7's bits, packets 9-12, packet 45 under a mask)."""
    found = {name for name, on in zip(CLIFF_HAZARDS, cliffs) if on}
    for name, bit in (("bump_right", oi.BUMP_RIGHT), ("bump_left", oi.BUMP_LEFT),
                      ("wheeldrop_right", oi.WHEELDROP_RIGHT), ("wheeldrop_left", oi.WHEELDROP_LEFT)):
        if bumps_wheeldrops & bit:
            found.add(name)
    bits = light_bumper & light_mask
    found.update(name for i, name in enumerate(LIGHT_BUMP_HAZARDS) if bits & (1 << i))
    return frozenset(found)


@dataclass(frozen=True)
class Change:
    """What one frame changed: hazards that began and hazards that cleared."""
    began: FrozenSet[str]
    cleared: FrozenSet[str]

    def __bool__(self) -> bool:
        return bool(self.began or self.cleared)


@dataclass
class SafetyStop:
    """Tracks active hazards and gates wheel commands; counts every onset and every blocked command."""
    active: FrozenSet[str] = frozenset()
    onsets: Dict[str, int] = field(default_factory=lambda: {name: 0 for name in HAZARDS})
    blocked_commands: int = 0

    @property
    def stopping(self) -> bool:
        return bool(self.active)

    def observe(self, hazards: FrozenSet[str]) -> Change:
        change = Change(hazards - self.active, self.active - hazards)
        for name in change.began:
            self.onsets[name] += 1
        self.active = hazards
        return change

    def gate(self, left_mm_s: float, right_mm_s: float) -> Tuple[float, float]:
        """The wheel speeds allowed now: the forward part of the mean removed while a hazard is active."""
        if not self.active:
            return left_mm_s, right_mm_s
        forward = (left_mm_s + right_mm_s) / 2.0
        if forward <= 0.0:
            return left_mm_s, right_mm_s
        self.blocked_commands += 1
        return left_mm_s - forward, right_mm_s - forward

    def describe(self) -> str:
        return ", ".join(sorted(self.active)) or "none"

    def counters(self) -> List[Tuple[str, int]]:
        return [(f"{name} events", self.onsets[name]) for name in HAZARDS] + \
            [("forward commands blocked", self.blocked_commands)]
