"""percepts.manifest (what `check_asl --lint` reads programs against) lists what the perception cores produce."""
from pathlib import Path

from jasonpy import manifest, wire

from mailbot_perception.battery import battery_literals
from mailbot_perception.line_sensor import LINE_STATES, interpret
from mailbot_perception.navigation import DIRECTIONS, NO_DESTINATION
from mailbot_perception.post_tracker import UNKNOWN

MANIFEST = Path(__file__).resolve().parents[1] / "percepts.manifest"


def _values(name: str, arity: int, index: int):
    entry = manifest.load([MANIFEST]).get("percepts", name, arity)
    assert entry is not None, f"{name}/{arity} missing from {MANIFEST}"
    return set(entry.args[index])


def test_battery_states_are_those_of_the_manifest():
    produced = set()
    for ratio in [k / 1000 for k in range(1001)]:
        for text in battery_literals(ratio):
            produced.add(wire.atom_arg(wire.parse_literal(text), 0))
    assert produced == _values("battery", 1, 0)


def test_line_states_are_those_of_the_manifest():
    readings = {interpret(bits) for bits in [(a, b, c) for a in (0, 1) for b in (0, 1) for c in (0, 1)]}
    assert readings == set(LINE_STATES) == _values("line", 1, 0)


def test_directions_are_those_of_the_manifest():
    assert set(DIRECTIONS) | {NO_DESTINATION.direction} == _values("direction", 2, 1)
    assert NO_DESTINATION.direction == UNKNOWN


def test_the_manifest_names_postpoint_with_two_post_arguments():
    entry = manifest.load([MANIFEST]).get("percepts", "postPoint", 2)
    assert entry is not None and entry.args == ("atom", "atom") and entry.by == "sensor_node"


def test_hazard_percepts_are_those_of_the_manifest():
    from itertools import product

    from mailbot_perception.hazards import CLIFF_SIDES, LIGHT_SIDES, Contacts, HazardPercepts
    obstacles, cliffs = set(), set()
    for left, right, light in product((False, True), (False, True), product((False, True), repeat=6)):
        hp = HazardPercepts()
        hp.on_bumper(Contacts(left, right, light))
        for text in (hp.on_cliff((True,) * 4), hp.on_cliff((True,) * 4)):
            for lit in wire.parse_line(text) if text else ():
                {"obstacle": obstacles, "cliff": cliffs}[lit.functor].add(wire.atom_arg(lit, 0))
    hp = HazardPercepts()
    hp.on_wheeldrop()
    text = hp.on_cliff((True,) * 4)
    lifted = {lit.functor for lit in wire.parse_line(text)} & {"lifted"}
    assert obstacles == _values("obstacle", 1, 0) == set(LIGHT_SIDES) | {"front"}
    assert cliffs == _values("cliff", 1, 0) == set(CLIFF_SIDES)
    assert lifted and manifest.load([MANIFEST]).get("percepts", "lifted", 0) is not None
