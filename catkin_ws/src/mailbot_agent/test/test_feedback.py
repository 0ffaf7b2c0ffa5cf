"""Unit tests of action feedback: an intention waits for its action's status, failures run -!goal plans."""
import threading

import pytest

from mailbot_agent.feedback import FAILED, SUCCEEDED, TIMED_OUT, build_feedback_agent
from mailbot_agent.savi import PerceptionQueue, SaviLoop

PROGRAM = """
+go <- !g.
+!g <- act(1); act(2).
-!g[error(E), error_msg(M)] <- failed(E, M).
"""


class Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def make(tmp_path, program=PROGRAM, timeout=5.0):
    path = tmp_path / "prog.asl"
    path.write_text(program)
    actions, requests, warnings = [], [], []
    clock = Clock()
    agent = build_feedback_agent(path, "0", ["user"], actions.append, lambda m: None,
                                 lambda n, a: requests.append((n, a)), timeout, clock, warn=warnings.append)
    queue = PerceptionQueue(clock)
    return SaviLoop(agent, queue), queue, actions, requests, warnings, clock


def run_until_idle(loop, limit=12):
    """Cycles as the sensors would give them: a perception each (the same, so no new events)."""
    for _ in range(limit):
        loop.perceptions.put("go")
        loop.step(timeout=1)


def started(tmp_path, **kw):
    loop, q, actions, requests, warnings, clock = make(tmp_path, **kw)
    q.put("go")
    run_until_idle(loop)
    assert requests == [(1, "act(1)")] and actions == ["act(1)"]
    return loop, q, actions, requests, warnings, clock


def test_an_action_suspends_its_intention_until_it_succeeds(tmp_path):
    loop, q, actions, requests, _, _ = started(tmp_path)
    for _ in range(3):              # perceptions come and go: the intention still waits
        q.put("go")
        loop.step(timeout=1)
    assert requests == [(1, "act(1)")]
    assert loop.arch.answer(1, SUCCEEDED)
    run_until_idle(loop)
    assert requests == [(1, "act(1)"), (2, "act(2)")] and actions == ["act(1)", "act(2)"]


@pytest.mark.parametrize("status, reason, msg", [(FAILED, "no line in sight", "no line in sight"),
                                                 (TIMED_OUT, "after 8.0 s", "timed out: after 8.0 s")])
def test_a_failed_action_runs_the_goals_failure_plan_with_the_reason(tmp_path, status, reason, msg):
    loop, _, actions, _, _, _ = started(tmp_path)
    assert loop.arch.answer(1, status, reason)
    run_until_idle(loop)
    assert actions == ["act(1)", f'failed(action_failed,"{msg}")']


def test_an_action_not_answered_in_time_fails_as_timed_out(tmp_path):
    loop, q, actions, _, _, clock = started(tmp_path, timeout=5.0)
    clock.now += 4.9
    run_until_idle(loop)
    assert actions == ["act(1)"]
    clock.now += 0.2
    timed_out = loop.step(timeout=30)   # no perception needed: the deadline ends the wait
    assert timed_out.messages == 0 and timed_out.feedback == ("act(1)#1 failed: no answer within 5 s",)
    run_until_idle(loop)
    assert actions == ["act(1)", 'failed(action_failed,"no answer within 5 s")']


def test_a_late_or_unknown_or_repeated_status_is_refused_with_a_warning(tmp_path):
    loop, _, _, _, warnings, clock = started(tmp_path, timeout=5.0)
    assert not loop.arch.answer(7, SUCCEEDED)
    assert not loop.arch.answer(1, 9)
    assert loop.arch.answer(1, SUCCEEDED) and not loop.arch.answer(1, FAILED)
    assert len(warnings) == 3 and "id 7 is not pending" in warnings[0] and "unknown status 9" in warnings[1]


def test_an_answer_wakes_a_loop_waiting_for_perceptions(tmp_path):
    loop, _, _, requests, _, _ = started(tmp_path, timeout=1000.0)
    got = []
    waiter = threading.Thread(target=lambda: got.append(loop.step(timeout=30)))
    waiter.start()
    loop.arch.answer(1, SUCCEEDED)
    waiter.join(10)
    assert not waiter.is_alive() and got[0] is not None and got[0].messages == 0
    run_until_idle(loop)
    assert requests[-1] == (2, "act(2)")


def test_the_answer_for_a_dropped_intention_changes_nothing(tmp_path):
    program = PROGRAM + "+stop <- .drop_all_intentions; stopped.\n"
    loop, q, actions, _, _, _ = started(tmp_path, program=program)
    q.put("go stop")
    loop.step(timeout=1)
    run_until_idle(loop)
    # act(1)'s intention was dropped: only "stopped" (id 2) is still pending in the agent
    assert actions[-1] == "stopped" and [str(a) for a in loop.agent.C.PA.values()] == ["stopped"]
    assert loop.arch.answer(1, SUCCEEDED) and loop.arch.answer(2, SUCCEEDED)
    run_until_idle(loop)
    assert actions == ["act(1)", "stopped"] and len(loop.arch.pending) == 0 and not loop.agent.C.PA


def test_the_core_status_codes_are_the_messages_constants():
    from mailbot_agent.msg import ActionStatus
    assert (SUCCEEDED, FAILED, TIMED_OUT) == (ActionStatus.SUCCEEDED, ActionStatus.FAILED, ActionStatus.TIMED_OUT)
