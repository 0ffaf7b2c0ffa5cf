"""battery_translator's rule: charge ratio -> battery(low|ok|full) literals, bad values refused."""
import math

import pytest

from mailbot_perception.battery import BadCharge, BatteryThresholds, ChargeFilter, battery_literals
from mailbot_sim.faults import GARBAGE_CHARGES


@pytest.mark.parametrize("ratio, expected", [
    (0.0, ("battery(low)",)),
    (0.2499, ("battery(low)",)),
    (0.25, ("battery(ok)",)),        # "below 25 %" is strict
    (0.5, ("battery(ok)",)),
    (0.99, ("battery(ok)",)),        # "above 99 %" is strict
    (0.9901, ("battery(ok)", "battery(full)")),
    (1.0, ("battery(ok)", "battery(full)")),
])
def test_paper_thresholds(ratio, expected):
    assert battery_literals(ratio) == expected


def test_thresholds_are_parameters():
    t = BatteryThresholds(low=0.5, full=0.9)
    assert battery_literals(0.45, t) == ("battery(low)",)
    assert battery_literals(0.95, t) == ("battery(ok)", "battery(full)")


@pytest.mark.parametrize("bad", [math.nan, -0.01, 1.01, math.inf, -math.inf])
def test_impossible_ratios_are_refused(bad):
    with pytest.raises(BadCharge):
        battery_literals(bad)


def test_inconsistent_thresholds_are_refused():
    with pytest.raises(ValueError, match="low < full"):
        BatteryThresholds(low=0.9, full=0.5)


def test_the_garbage_a_tired_create_reports_makes_no_perception_and_the_good_readings_go_on():
    f = ChargeFilter()
    t = BatteryThresholds()
    assert f.message(0.30, 0.0, t) == "battery(ok)"
    reasons = []
    for k, garbage in enumerate(GARBAGE_CHARGES):
        with pytest.raises(BadCharge) as exc:
            f.message(garbage, 0.1 * (k + 1), t)
        reasons.append(str(exc.value))
    # each says why: 0.0 is a possible ratio, but not 0.3 a tenth of a second earlier
    assert "jump" in reasons[0] and "not in [0, 1]" in reasons[1] and "not a number" in reasons[4]
    assert f.dropped == len(GARBAGE_CHARGES)
    assert f.message(0.299, 0.7, t) == "battery(ok)"          # no battery(low) was ever made of 0.0
    assert f.message(0.249, 0.8, t) == "battery(low)"         # the true low still is


def test_a_new_charge_that_holds_steady_is_believed_and_a_quick_charge_is_followed():
    f = ChargeFilter()
    f.check(0.5, 0.0)
    assert all(f.check(0.05, 0.1 * k) is not None for k in range(1, 50))   # a swapped pack? not yet...
    assert f.check(0.05, 5.0) is None                                       # ...it held for 50 readings
    # the simulator's quick battery charges by 0.04 a reading: every reading is believed
    g = ChargeFilter()
    assert [g.check(0.30 + 0.04 * k, 0.1 * k) for k in range(15)] == [None] * 15
