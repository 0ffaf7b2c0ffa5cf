"""The paper's Listings 2-6 under every recorded scenario: asl_debug output equals Jason's trace byte for byte."""
import subprocess
import sys
from pathlib import Path

import pytest

from jasonpy.asl_debug import run

# Jason 3.3.2's own traces, recorded with the oracle (conformance/README.md says how)
CONFORMANCE = Path(__file__).resolve().parent / "conformance"

SCENARIOS = sorted(p.name[:-len(".listings.trace")]
                   for p in (CONFORMANCE / "golden").glob("*.listings.trace"))


def _expected(conf: Path, name: str) -> str:
    return (conf / "golden" / f"{name}.listings.trace").read_text()


@pytest.mark.parametrize("name", SCENARIOS)
def test_golden_trace(name):
    conf = CONFORMANCE
    trace = run(conf / "listings.asl", conf / "scenarios" / f"{name}.percepts",
                conf / "scenarios" / f"{name}.inbox")
    assert "".join(t + "\n" for t in trace) == _expected(conf, name)


@pytest.mark.parametrize("name", ["a_full_mission_L", "b_low_battery_mission_L"])
def test_golden_trace_without_tro(name):
    # README 5.4: with tail-recursion optimisation off every trace is identical
    conf = CONFORMANCE
    trace = run(conf / "listings.asl", conf / "scenarios" / f"{name}.percepts",
                conf / "scenarios" / f"{name}.inbox", tro=False)
    assert "".join(t + "\n" for t in trace) == _expected(conf, name)


def test_asl_debug_command_line():
    conf = CONFORMANCE
    name = "a_full_mission_L"
    out = subprocess.run([sys.executable, "-m", "jasonpy.asl_debug", str(conf / "listings.asl"),
                          str(conf / "scenarios" / f"{name}.percepts"), "--inbox",
                          str(conf / "scenarios" / f"{name}.inbox"), "--agent-name", "0"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout == _expected(conf, name)


def test_asl_debug_reports_syntax_error(tmp_path):
    bad = tmp_path / "bad.asl"
    bad.write_text("+!g <- a(.\n")
    percepts = tmp_path / "p.percepts"
    percepts.write_text("\n")
    out = subprocess.run([sys.executable, "-m", "jasonpy.asl_debug", str(bad), str(percepts)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 1
    assert out.stderr.startswith(f"{bad}:1:")
