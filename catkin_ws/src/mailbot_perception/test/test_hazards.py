"""The hazard translator's rule: bumper, cliff and wheel drop news -> obstacle/cliff/lifted literals."""
import pytest

from mailbot_perception.hazards import Contacts, HazardPercepts, cliff_sides, obstacle_sides

NO_CLIFF = (False,) * 4
LIGHT = lambda *bits: tuple(i in bits for i in range(6))  # noqa: E731


@pytest.mark.parametrize("contacts, sides", [
    (Contacts(), ()),
    (Contacts(left=True, right=True), ("front",)),
    (Contacts(left=True), ("left",)),
    (Contacts(right=True), ("right",)),
    (Contacts(light=LIGHT(2)), ("front",)),              # center left
    (Contacts(light=LIGHT(0)), ("left",)),
    (Contacts(light=LIGHT(5)), ("right",)),
    (Contacts(left=True, light=LIGHT(3, 5)), ("front", "left", "right")),
])
def test_obstacle_sides(contacts, sides):
    assert obstacle_sides(contacts) == sides


def test_cliff_sides_join_the_two_front_sensors():
    assert cliff_sides((False, True, True, False)) == ("front",)
    assert cliff_sides((True, False, False, True)) == ("left", "right")
    assert cliff_sides(NO_CLIFF) == ()


def test_a_line_per_cliff_update_empty_when_clear():
    h = HazardPercepts()
    assert h.on_cliff(NO_CLIFF) == ""
    h.on_bumper(Contacts(left=True, right=True))
    assert h.on_cliff((False, False, True, False)) == "obstacle(front)"          # a cliff needs two updates
    assert h.on_cliff((False, False, True, False)) == "obstacle(front) cliff(front)"
    h.on_bumper(Contacts())
    assert h.on_cliff(NO_CLIFF) == ""


def test_lifted_replaces_the_cliffs_it_causes_and_ends_two_updates_after_the_last_wheeldrop():
    h = HazardPercepts()
    lines = []
    # the first update of the lift: the cliffs before the news of the wheels
    for wheeldrop, cliffs in ((False, (True,) * 4), (True, (True,) * 4), (True, (True,) * 4),
                              (False, NO_CLIFF), (False, NO_CLIFF), (False, (True, False, False, False)),
                              (False, (True, False, False, False))):
        if wheeldrop:
            h.on_wheeldrop()
        lines.append(h.on_cliff(cliffs))
    assert lines == ["", "lifted", "lifted", "lifted", "", "", "cliff(left)"]
