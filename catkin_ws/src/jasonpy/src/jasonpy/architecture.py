"""The seam between the reasoner and its world: perceive, act (feedback now or later), mail, send.

`PendingActions` keeps the actions whose feedback comes later (from another thread, or never).
"""
from __future__ import annotations

import logging
import threading
from collections import defaultdict
from typing import Dict, List, Optional, Tuple

from .semantics.circumstance import ActionExec
from .semantics.message import Message, MessageError, parse_message

log = logging.getLogger("jasonpy")


class AgentArchitecture:
    """Override these in a subclass (a ROS node, a simulator, a test driver).

    * perceive() -> list of literal strings or parsed literals (None = no belief update)
    * act(action) -> start `action.term`; later call `self.agent.action_feedback(action, ok)`
    * check_mail() -> list of Message objects or `<mid,sender,ilf,receiver,content>` strings
    * send(message) / broadcast(message) -> deliver an outgoing Message
    """

    agent = None  # set by Agent

    def perceive(self):
        return None

    def act(self, action: ActionExec) -> None:
        self.agent.action_feedback(action, True)

    def check_mail(self) -> list:
        return []

    def send(self, message: Message) -> None:
        log.info("send %s", message)

    def broadcast(self, message: Message) -> None:
        message.receiver = "BROADCAST"
        self.send(message)

    def print_line(self, text: str) -> None:
        log.info("[%s] %s", self.agent.name if self.agent else "?", text)


class ScriptedArchitecture(AgentArchitecture):
    """The conformance harness (README section 3): one percept line per cycle, a scheduled inbox,
    actions succeed at once, and every action / outgoing message is recorded as a trace line."""

    def __init__(self, percept_lines: List[str], inbox: Optional[Dict[int, List[str]]] = None,
                 agent_name: str = "0") -> None:
        self.lines = percept_lines
        self.inbox = inbox or {}
        self.agent_name = agent_name
        self.trace: List[str] = []
        self.printed: List[str] = []

    @staticmethod
    def read_inbox(text: str) -> Dict[int, List[str]]:
        out: Dict[int, List[str]] = defaultdict(list)
        for n, line in enumerate(text.splitlines(), 1):
            line = line.strip()
            if not line:
                continue
            cyc, _, msg = line.partition(" ")
            try:
                out[int(cyc)].append(msg)
            except ValueError:
                log.warning("inbox line %d: no cycle number: %r", n, line)
        return out

    def perceive(self):
        k = self.agent.cycle
        line = self.lines[k - 1] if 0 < k <= len(self.lines) else ""
        return line.split()

    def check_mail(self) -> list:
        out = []
        for raw in self.inbox.get(self.agent.cycle, ()):
            try:
                m = parse_message(raw)
            except MessageError as e:
                log.warning("dropping malformed message at cycle %d: %s", self.agent.cycle, e)
                continue
            if m.receiver in ("BROADCAST", self.agent_name):
                out.append(m)
        return out

    def act(self, action: ActionExec) -> None:
        self.trace.append(f"cycle {self.agent.cycle} action {action.term}")
        self.agent.action_feedback(action, True)

    def send(self, message: Message) -> None:
        self.trace.append(f"cycle {self.agent.cycle} outbox {message}")

    def print_line(self, text: str) -> None:
        self.printed.append(text)
        super().print_line(text)


class PendingActions:
    """Actions whose outcome comes later, from another thread, each under a fresh id with a deadline.

    The agent is not thread-safe, so `answer` (any thread) only records an outcome; `settle` (the
    reasoning thread, before a cycle) hands the answers and the expired actions to
    `agent.action_feedback`, after which the suspended intentions resume or fail as in Jason.
    An action whose intention was dropped meanwhile (.drop_all_intentions) is forgotten quietly.
    """

    def __init__(self, timeout: float, clock) -> None:
        if not timeout > 0:
            raise ValueError(f"an action timeout must be positive, not {timeout}")
        self.timeout = timeout
        self.clock = clock
        self._lock = threading.Lock()
        self._pending: Dict[int, Tuple[ActionExec, float]] = {}   # id -> (action, deadline)
        self._answers: List[Tuple[int, bool, str]] = []
        self._next_id = 1

    def start(self, action: ActionExec) -> int:
        with self._lock:
            n = self._next_id
            self._next_id += 1
            self._pending[n] = (action, self.clock() + self.timeout)
            return n

    def answer(self, n: int, ok: bool, reason: str = "") -> bool:
        """Record the outcome of action `n`; False when it is not pending (unknown, late or answered)."""
        with self._lock:
            if n not in self._pending or any(a[0] == n for a in self._answers):
                return False
            self._answers.append((n, bool(ok), reason))
            return True

    def __len__(self) -> int:
        return len(self._pending)

    def waiting(self) -> bool:
        """Whether `settle` has something to hand over now (an answer, or an action past its deadline)."""
        now = self.clock()
        with self._lock:
            return bool(self._answers) or any(d <= now for _, d in self._pending.values())

    def due_in(self) -> Optional[float]:
        """Seconds (on `clock`) until the next deadline; None with nothing pending."""
        with self._lock:
            if not self._pending:
                return None
            return max(0.0, min(d for _, d in self._pending.values()) - self.clock())

    def settle(self, agent) -> List[Tuple[int, str, bool, str]]:
        """Hand answers and timeouts to the agent; returns (id, action, ok, reason) of each."""
        now = self.clock()
        with self._lock:
            answers, self._answers = self._answers, []
            expired = [(n, False, f"no answer within {self.timeout:g} s")
                       for n, (_, d) in self._pending.items() if d <= now and all(a[0] != n for a in answers)]
            done = []
            for n, ok, reason in answers + expired:
                action = self._pending.pop(n)[0]
                done.append((n, action, ok, reason))
        out = []
        for n, action, ok, reason in done:
            if agent.C.PA.get(action.intention.id) is action:
                agent.action_feedback(action, ok, reason or None)
            out.append((n, str(action.term), ok, reason))
        return out
