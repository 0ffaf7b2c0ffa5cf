"""The seam between the reasoner and its world: perceive, act (feedback now or later), mail, send."""
from __future__ import annotations

import logging
from collections import defaultdict
from typing import Dict, List, Optional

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
