"""The launch files lint the agent program against the robot's manifests while roslaunch reads them:
the programs of asl/ pass, a program with a lint error stops the launch with file:line:col.

`roslaunch --dump-params` evaluates the files' `<param command=...>` exactly as a launch does, and
needs no master."""
import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
LAUNCHES = ["sim.launch", "robot.launch"]


def _dump(launch: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["roslaunch", "--dump-params", str(REPO / "launch" / launch), *args],
                          capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("launch", LAUNCHES)
@pytest.mark.parametrize("program", sorted(p.name for p in (REPO / "asl").glob("*.asl")))
def test_the_programs_of_asl_pass_the_launch_check(launch, program):
    res = _dump(launch, f"asl:={REPO / 'asl' / program}")
    assert res.returncode == 0, res.stderr
    assert re.search(rf"asl_summary: '\S*/{re.escape(program)}: \d+ plans", res.stdout), res.stdout
    assert ": singleton: " not in res.stderr and "lint: no " not in res.stderr


@pytest.mark.parametrize("launch", LAUNCHES)
def test_a_lint_error_stops_the_launch_with_file_line_col(launch, tmp_path):
    bad = tmp_path / "bad.asl"
    text = (REPO / "asl" / "mailbot.asl").read_text()
    bad.write_text(text.replace("line(center) &", "line(centre) &", 1))
    line = text[:text.index("line(center) &")].count("\n") + 1
    res = _dump(launch, f"asl:={bad}")
    # --dump-params exits 0 even then; a launch stops on this error before any node starts
    assert "asl_summary:" not in res.stdout
    assert f"{bad}:{line}:" in res.stderr and ": unknown-percept: line(centre)" in res.stderr
    assert "Cannot load command parameter [mailbot/asl_summary]" in res.stderr
