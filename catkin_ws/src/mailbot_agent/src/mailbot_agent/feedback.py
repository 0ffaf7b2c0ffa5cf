"""Action feedback (`~action_feedback`): an action completes or fails when the robot says so.

SAVI reports every action successful the moment it is published. Here each action goes out with a
fresh id (on `action_requests`, and as before on `actions` for the tools and bags that read it),
its intention stays suspended (Jason's pending actions) until a status with that id comes back or
the timeout passes, and a failure or a timeout fails the action as in Jason: the `-!goal` plan runs
with `error(action_failed)` and `error_msg(REASON)` in its annotations.

No rospy here: the reasoner node wires `publish_request` and `answer` to its topics.
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Callable, Optional

from jasonpy.architecture import PendingActions

from mailbot_agent.savi import Inbox, SaviArchitecture, Warn

_log = logging.getLogger("mailbot_agent.feedback")

# msg/ActionStatus.msg's constants (the core must not import the generated messages)
SUCCEEDED, FAILED, TIMED_OUT = 0, 1, 2
STATUS_NAMES = {SUCCEEDED: "succeeded", FAILED: "failed", TIMED_OUT: "timed out"}


@dataclass(frozen=True)
class Outcome:
    """One action's end, as its cycle's report lists it."""
    id: int
    action: str
    ok: bool
    reason: str

    def __str__(self) -> str:
        return f"{self.action}#{self.id} " + ("succeeded" if self.ok else f"failed: {self.reason}")


def status_reason(status: int, reason: str) -> str:
    """The reason the agent reads in error_msg: a timeout says so, whoever noticed it."""
    if status == TIMED_OUT:
        return f"timed out: {reason}" if reason else "timed out"
    return reason or "failed"


class FeedbackArchitecture(SaviArchitecture):
    """SaviArchitecture whose actions wait for their status (or `timeout`, on `clock`) to complete."""

    def __init__(self, inbox: Inbox, publish_action: Callable[[str], None],
                 publish_outbox: Callable[[str], None], publish_request: Callable[[int, str], None],
                 timeout: float, clock: Callable[[], float] = time.monotonic, info: Warn = _log.info,
                 warn: Warn = _log.warning) -> None:
        super().__init__(inbox, publish_action, publish_outbox, info)
        self.publish_request = publish_request
        self.pending = PendingActions(timeout, clock)
        self.warn = warn

    def act(self, action) -> None:
        text = str(action.term)
        n = self.pending.start(action)
        self.acted.append(text)
        self.publish_action(text)
        self.publish_request(n, text)

    def answer(self, n: int, status: int, reason: str = "") -> bool:
        """A status from the robot (any thread). One for an id not pending is refused with a warning."""
        if status not in STATUS_NAMES:
            self.warn(f"action_status: id {n}: unknown status {status} (expected 0 succeeded, 1 failed, "
                      f"2 timed out); ignored")
            return False
        if not self.pending.answer(n, status == SUCCEEDED, status_reason(status, reason)):
            self.warn(f"action_status: id {n} is not pending (never requested, answered twice, or after "
                      f"its {self.pending.timeout:g} s timeout); ignored")
            return False
        self.wake()
        return True

    def feedback_waiting(self) -> bool:
        return self.pending.waiting() or bool(self.agent.C.FA)

    def feedback_due_in(self) -> Optional[float]:
        return self.pending.due_in()

    def settle_feedback(self) -> None:
        for n, text, ok, reason in self.pending.settle(self.agent):
            self.outcomes.append(Outcome(n, text, ok, reason))
            if not ok:
                self.info(f"[{self.agent.name}] action {text} (id {n}) failed: {reason}")


def build_feedback_agent(asl_path, agent_name: str, trusted_senders, publish_action: Callable[[str], None],
                         publish_outbox: Callable[[str], None], publish_request: Callable[[int, str], None],
                         timeout: float, clock: Callable[[], float] = time.monotonic, accept_plans: bool = False,
                         warn: Warn = _log.warning, info: Warn = _log.info, debug: Warn = _log.debug):
    """As savi.build_agent, with actions that wait for their status; `clock` times both the actions'
    timeouts and `.wait`."""
    from jasonpy import Agent
    inbox = Inbox(agent_name, trusted_senders, warn, debug)
    arch = FeedbackArchitecture(inbox, publish_action, publish_outbox, publish_request, timeout, clock, info, warn)
    return Agent.from_file(asl_path, name=agent_name, arch=arch, accept_plans=accept_plans, clock=clock)
