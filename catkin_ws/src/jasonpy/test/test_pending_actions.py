"""PendingActions: actions answered later from another thread, or failed on their deadline."""
import threading

import pytest

from jasonpy import Agent, AgentArchitecture
from jasonpy.architecture import PendingActions

PROGRAM = "!s.\n+!s <- move; after.\n-!s[error(E), error_msg(M)] <- recover(E, M).\n"


class LaterArch(AgentArchitecture):
    def __init__(self, clock):
        self.pending = PendingActions(5.0, clock)
        self.started = []

    def act(self, action):
        self.started.append((self.pending.start(action), str(action.term)))


def run(program=PROGRAM):
    now = [0.0]
    arch = LaterArch(lambda: now[0])
    ag = Agent.from_text(program, arch=arch)
    for _ in range(4):
        ag.reasoning_cycle()
    return ag, arch, now


def cycles(ag, arch, n=4):
    for _ in range(n):
        arch.pending.settle(ag)
        ag.reasoning_cycle()


def test_an_answer_from_another_thread_resumes_the_intention_at_settle():
    ag, arch, _ = run()
    assert arch.started == [(1, "move")] and not arch.pending.waiting()
    th = threading.Thread(target=lambda: arch.pending.answer(1, True))
    th.start()
    th.join()
    assert arch.pending.waiting()
    ag.reasoning_cycle()
    assert arch.started == [(1, "move")]           # nothing until settled in the reasoning thread
    cycles(ag, arch)
    assert arch.started == [(1, "move"), (2, "after")]


def test_a_failure_answer_runs_the_failure_plan_with_the_reason():
    ag, arch, _ = run()
    assert arch.pending.answer(1, False, "blocked")
    cycles(ag, arch)
    assert arch.started[-1][1] == 'recover(action_failed,"blocked")'


def test_the_deadline_fails_an_unanswered_action_and_a_late_answer_is_refused():
    ag, arch, now = run()
    assert arch.pending.due_in() == pytest.approx(5.0)
    now[0] = 4.0
    assert not arch.pending.waiting() and arch.pending.due_in() == pytest.approx(1.0)
    now[0] = 5.0
    assert arch.pending.waiting()
    assert arch.pending.settle(ag) == [(1, "move", False, "no answer within 5 s")]
    cycles(ag, arch)
    assert arch.started[-1][1] == 'recover(action_failed,"no answer within 5 s")'
    assert not arch.pending.answer(1, True) and len(arch.pending) == 1   # recover(...) is pending now


def test_a_timeout_must_be_positive():
    with pytest.raises(ValueError):
        PendingActions(0.0, lambda: 0.0)
