"""The simulator's pace on the wall clock: late wake-ups made up, a stall not made up in a burst."""
import pytest

from mailbot_sim.pacing import Pacer


def _ticks(pacer, start, work, until):
    """Wall times of the ticks, each taking `work(i)` wall s, the sleeps as the pacer says."""
    now, out, i = start, [], 0
    pacer.restart(start)
    while now < until:
        out.append(now)
        now += work(i)
        now += pacer.after_tick(now)
        i += 1
    return out


def test_ticks_come_one_period_apart_and_a_late_wakeup_is_made_up():
    pacer = Pacer(period=0.01, catch_up=0.02)
    ticks = _ticks(pacer, 0.0, lambda i: 0.015 if i == 3 else 0.001, 1.0)
    # the tick that overran by 5 ms is made up at once: the 100 ticks of the second are all there
    assert len(ticks) == 100
    assert ticks[10] == pytest.approx(0.10) and ticks[99] == pytest.approx(0.99)


def test_a_stall_longer_than_the_catch_up_is_not_made_up_in_a_burst():
    pacer = Pacer(period=0.01, catch_up=0.02)
    ticks = _ticks(pacer, 0.0, lambda i: 0.2 if i == 10 else 0.001, 1.0)
    gaps = [b - a for a, b in zip(ticks, ticks[1:])]
    # after the 0.2 s stall the ticks go on a period apart: none back to back to make the 0.2 s up
    assert min(gaps[11:]) == pytest.approx(0.01)
    assert len(ticks) == 100 - 19     # the stall's ticks are lost: sim time ran slower
    burst = _ticks(Pacer(period=0.01, catch_up=0.25), 0.0, lambda i: 0.2 if i == 10 else 0.001, 1.0)
    assert len(burst) == 100          # what a catch-up of 0.25 s did: 19 ticks 1 ms apart
    assert Pacer(period=0.01).after_tick(0.0) == pytest.approx(0.01)


def test_restart_after_a_pause_starts_from_now():
    pacer = Pacer(period=0.01)
    pacer.restart(0.0)
    pacer.after_tick(0.001)
    pacer.restart(5.0)                      # paused for 5 s
    assert pacer.after_tick(5.001) == pytest.approx(0.009)
