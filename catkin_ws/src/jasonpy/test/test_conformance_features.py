"""Jason 3.3.2 conformance beyond the shared cases: each program of conformance/features reproduces
the trace Jason itself gave for it (recorded with the oracle, conformance/features/README.md)."""
from pathlib import Path

import pytest

from jasonpy.asl_debug import run

FEATURES = Path(__file__).resolve().parent / "conformance" / "features"

CASES = sorted(p.stem for p in FEATURES.glob("*.asl"))


def test_every_case_has_its_recorded_files():
    # with the 18 shared cases of conformance/language, at least 100 programs (issue 12)
    assert len(CASES) + len(list((FEATURES.parent / "language").glob("*.asl"))) >= 100
    for name in CASES:
        for ext in ("percepts", "inbox", "trace"):
            assert (FEATURES / f"{name}.{ext}").is_file(), f"{name}.{ext} is missing"


@pytest.mark.parametrize("name", CASES)
def test_feature_case(name):
    # Jason accepts plans from others by default (tellHow): the oracle ran that way
    trace = run(FEATURES / f"{name}.asl", FEATURES / f"{name}.percepts", FEATURES / f"{name}.inbox",
                accept_plans=True)
    assert "".join(t + "\n" for t in trace) == (FEATURES / f"{name}.trace").read_text()
