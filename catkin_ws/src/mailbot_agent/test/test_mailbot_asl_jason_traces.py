"""asl/mailbot.asl and asl/mailbot_priorities.asl under jasonpy give Jason 3.3.2's own traces (test/jason/).

The traces were recorded from the real Jason on the programs as they are in asl/ (jason/README.md
says how); jasonpy's debug driver runs the same files here, no ROS master.
"""
from pathlib import Path
from typing import List

import pytest

from jasonpy.asl_debug import run

REPO = Path(__file__).resolve().parents[4]
JASON = Path(__file__).resolve().parent / "jason"
PROGRAMS = ["mailbot", "mailbot_priorities"]

# the atPostPoint plan's end, as both programs write it (the control below adds a reset after it)
STOP = "followPath(atPostPoint,A,B));\n\t\tdrive(stop)."


def _jason(name: str, program: str) -> List[str]:
    return (JASON / f"{name}.{program}.trace").read_text().splitlines()


def _python(name: str, asl: Path) -> List[str]:
    return run(asl, JASON / f"{name}.percepts", JASON / f"{name}.inbox")


def _follows_after_post_point(trace: List[str]) -> List[str]:
    """The followPath broadcasts after the first atPostPoint one, in order."""
    said = [line.split(",BROADCAST,", 1)[1][:-1] for line in trace if ",BROADCAST," in line]
    at = next(i for i, s in enumerate(said) if s.startswith("followPath(atPostPoint,"))
    return [s for s in said[at + 1:] if s.startswith("followPath(")]


@pytest.mark.parametrize("program", PROGRAMS)
def test_creep_count_trace_is_jasons_line_for_line(program):
    expected = _jason("creep_count", program)
    assert len(expected) > 30 and any(" action drive(spiral)" in t for t in expected)
    assert _python("creep_count", REPO / "asl" / f"{program}.asl") == expected


@pytest.mark.parametrize("program", PROGRAMS)
def test_the_creeps_used_before_a_post_point_are_not_given_back_after_it(program):
    # Jason's trace itself: the line lost two creeps before post2, its code missed after the stop:
    # one creep left, then the search (a line lost leaving a post is looked for, not driven past)
    follows = _follows_after_post_point(_jason("creep_count", program))
    assert follows[:3] == ["followPath(creep,2)", "followPath(lost)", "followPath(lost)"]


@pytest.mark.parametrize("program", PROGRAMS)
def test_with_a_reset_at_the_post_point_the_trace_differs(program, tmp_path):
    # control: the variant tried and dropped (-+tapeEnd(0) after the stop: 3 creeps again after a post,
    # and 5.6 cm off the tape in the tunnels' clean trials) gives another trace: the tests above pin it
    text = (REPO / "asl" / f"{program}.asl").read_text()
    assert text.count(STOP) == 1
    variant = tmp_path / f"{program}.asl"
    variant.write_text(text.replace(STOP, STOP[:-1] + ";\n\t\t-+tapeEnd(0)."))
    trace = _python("creep_count", variant)
    assert trace != _jason("creep_count", program)
    assert _follows_after_post_point(trace)[:4] == ["followPath(creep,0)", "followPath(creep,1)",
                                                    "followPath(creep,2)", "followPath(lost)"]
