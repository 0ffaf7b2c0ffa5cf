"""asl/mailbot_priorities.asl: its behaviour does not depend on the order its plans are written in.

Every conformance scenario (jasonpy/test/conformance) is run with the program as written and with
its plans shuffled into 20 random orders (seeded: a failure is reproducible); every trace must be
the same. The control: mailbot.asl, which has no priorities, changes under the same shuffles.
"""
import random
import re
from pathlib import Path
from typing import List

import pytest

from jasonpy import Agent, ScriptedArchitecture, parse_program
from jasonpy.syntax.plans import Program

REPO = Path(__file__).resolve().parents[4]
PRIORITIES = REPO / "asl" / "mailbot_priorities.asl"
MAILBOT = REPO / "asl" / "mailbot.asl"
SCENARIOS = REPO / "catkin_ws" / "src" / "jasonpy" / "test" / "conformance" / "scenarios"
NAMES = sorted(p.stem for p in SCENARIOS.glob("*.percepts"))
SHUFFLES = 20


def _trace(program: Program, name: str) -> List[str]:
    lines = (SCENARIOS / f"{name}.percepts").read_text().split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    inbox = SCENARIOS / f"{name}.inbox"
    box = ScriptedArchitecture.read_inbox(inbox.read_text()) if inbox.exists() else {}
    arch = ScriptedArchitecture(lines, box)
    agent = Agent(program, arch=arch)
    for _ in lines:
        agent.reasoning_cycle()
    return arch.trace


def _shuffled(path: Path, seed: int) -> Program:
    program = parse_program(path.read_text(), str(path))   # fresh Plan objects: labels are per library
    random.Random(seed).shuffle(program.plans)
    return program


def test_every_scenario_is_found():
    assert len(NAMES) == 14


@pytest.mark.parametrize("name", NAMES)
def test_priorities_program_gives_the_same_trace_in_any_plan_order(name):
    expected = _trace(parse_program(PRIORITIES.read_text(), str(PRIORITIES)), name)
    assert any(" action " in line for line in expected)
    for seed in range(SHUFFLES):
        assert _trace(_shuffled(PRIORITIES, seed), name) == expected, f"plan order of seed {seed}"


def test_without_priorities_plan_order_changes_the_trace():
    # the property above is the priorities' doing: the same shuffles change mailbot.asl's behaviour
    name = "a_full_mission"
    expected = _trace(parse_program(MAILBOT.read_text(), str(MAILBOT)), name)
    changed = sum(_trace(_shuffled(MAILBOT, seed), name) != expected for seed in range(SHUFFLES))
    assert changed >= SHUFFLES // 2


def test_priorities_put_the_battery_ahead_of_the_mission():
    # b: battery(low) is perceived behind a queued !followPath: Jason handles it a cycle later
    # (conformance README 5.2); with priorities its plan is selected first, so charging starts earlier
    def first_low(path: Path) -> int:
        for line in _trace(parse_program(path.read_text(), str(path)), "b_low_battery_mission"):
            if "batteryLow(duringMission" in line:
                return int(line.split()[1])
        raise AssertionError("no batteryLow(duringMission) broadcast")
    assert first_low(PRIORITIES) < first_low(MAILBOT)


def test_the_priorities_program_is_mailbot_asl_with_labels_only():
    # "The plans are mailbot.asl's, unchanged": a plan changed in one file only (the line lost for
    # good, then the creep reset) made the two programs act differently on the same percepts
    def unlabelled(path: Path):
        program = parse_program(path.read_text(), str(path))
        anonymous = lambda x: re.sub(r"\b_\d+\b", "_", str(x))   # noqa: E731  (numbered per parse)
        return ([anonymous(b) for b in program.beliefs], [anonymous(g) for g in program.goals],
                sorted(re.sub(r"^@\S+ ", "", anonymous(p)) for p in program.plans))   # without its label
    assert unlabelled(PRIORITIES) == unlabelled(MAILBOT)
