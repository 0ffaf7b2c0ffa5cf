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

# the atPostPoint plan's creep reset, as both programs write it (the control below removes it)
RESET = "drive(stop);\n\t\t-+tapeEnd(0)."   # the atPostPoint plan's stop, then the reset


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
def test_creep_reset_trace_is_jasons_line_for_line(program):
    expected = _jason("creep_reset", program)
    assert len(expected) > 30 and any(" action drive(spiral)" in t for t in expected)
    assert _python("creep_reset", REPO / "asl" / f"{program}.asl") == expected


@pytest.mark.parametrize("program", PROGRAMS)
def test_the_edge_after_a_post_point_gets_its_three_creeps_before_the_search(program):
    # Jason's trace itself: the line lost two creeps before post2, its code missed after the stop
    follows = _follows_after_post_point(_jason("creep_reset", program))
    assert follows[:4] == ["followPath(creep,0)", "followPath(creep,1)", "followPath(creep,2)",
                           "followPath(lost)"]


@pytest.mark.parametrize("program", PROGRAMS)
def test_without_the_reset_the_creeps_left_from_the_last_edge_cut_the_next_short(program, tmp_path):
    # control: the program as it was before the reset gives another trace, so the tests above pin it
    text = (REPO / "asl" / f"{program}.asl").read_text()
    assert text.count(RESET) == 1
    old = tmp_path / f"{program}.asl"
    old.write_text(text.replace(RESET, "drive(stop)."))
    trace = _python("creep_reset", old)
    assert trace != _jason("creep_reset", program)
    assert _follows_after_post_point(trace)[:2] == ["followPath(creep,2)", "followPath(lost)"]
