"""Jason 3.3.2 language conformance: each small program of conformance/language (copied from the team's shared/conformance) reproduces its trace."""
from pathlib import Path

import pytest

from jasonpy.asl_debug import run

# Jason 3.3.2's own traces, recorded with the oracle (conformance/README.md says how)
CONFORMANCE = Path(__file__).resolve().parent / "conformance"

CASES = sorted(p.stem for p in (CONFORMANCE / "language").glob("*.asl"))


def test_all_eighteen_cases_are_collected():
    assert len(CASES) == 18


@pytest.mark.parametrize("name", CASES)
def test_language_case(name):
    d = CONFORMANCE / "language"
    trace = run(d / f"{name}.asl", d / f"{name}.percepts", d / f"{name}.inbox")
    assert "".join(t + "\n" for t in trace) == (d / f"{name}.trace").read_text()


@pytest.mark.parametrize("name", CASES)
def test_language_case_without_tro(name):
    # the language README: identical traces with tail-recursion optimisation off
    d = CONFORMANCE / "language"
    trace = run(d / f"{name}.asl", d / f"{name}.percepts", d / f"{name}.inbox", tro=False)
    assert "".join(t + "\n" for t in trace) == (d / f"{name}.trace").read_text()
