"""What the dispatcher says to a robot's inbox and how it reads the robot's outbox (no ROS here).

To the robot: Jason messages from sender `dispatcher`, addressed to the agent by name
(``<m12,dispatcher,achieve,mailbot1,collectAndDeliverMail(post1,post4)>``). From the robot: the
progress broadcasts of asl/mailbot.asl (mailbot_agent.progress reads them) and the answers to the
dispatcher's askOne about `mailMission(S,R)` and `haveMail`, which is how it learns, after a restart
of either side, what the robot is doing. `RobotLink` holds one robot's pending questions.
"""
from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Tuple

from jasonpy import Message, MessageError, Struct, parse_message
from mailbot_agent.progress import describe

from .dispatch import Dispatcher, Send

SENDER = "dispatcher"
ASK_MISSION, ASK_MAIL = "mailMission(S,R)", "haveMail"


class MessageIds:
    """mN ids that do not repeat across restarts of the dispatcher (they start from the wall clock in ms)."""

    def __init__(self, start: Optional[int] = None) -> None:
        self._next = itertools.count(start if start is not None else int(time.time() * 1000))

    def __call__(self) -> str:
        return f"m{next(self._next)}"


def inbox_text(send: Send, mid: str) -> str:
    """The inbox string for one Send; MessageError-free by construction (contents are wire literals)."""
    return f"<{mid},{SENDER},{send.performative},{send.robot},{send.content}>"


@dataclass
class RobotLink:
    """One robot's side of the conversation: its pending askOne questions and their answers."""
    name: str
    asked: Dict[str, str] = field(default_factory=dict)          # mid -> which question
    answers: Dict[str, object] = field(default_factory=dict)     # question -> answer

    def questions(self, new_id: Callable[[], str]) -> List[Tuple[Send, str]]:
        """The two askOne messages (with their ids) that make the robot say what it is doing."""
        self.asked.clear()
        self.answers.clear()
        out = []
        for q in (ASK_MISSION, ASK_MAIL):
            mid = new_id()
            self.asked[mid] = q
            out.append((Send(self.name, "askOne", q), mid))
        return out

    @property
    def asking(self) -> bool:
        return bool(self.asked)

    def answer(self, msg: Message) -> Optional[Tuple[Optional[Tuple[str, str]], bool]]:
        """Take a reply; (mission, have_mail) once both questions are answered, else None."""
        q = self.asked.get(msg.in_reply_to or "")
        if q is None:
            return None
        content = msg.content
        if q == ASK_MISSION:
            known = (msg.ilf == "tell" and type(content) is Struct and content.functor == "mailMission"
                     and len(content.args) == 2)
            self.answers[q] = (str(content.args[0]), str(content.args[1])) if known else None
        else:
            self.answers[q] = msg.ilf == "tell"
        if len(self.answers) < 2:
            return None
        self.asked.clear()
        return self.answers[ASK_MISSION], bool(self.answers[ASK_MAIL])


def apply_outbox(d: Dispatcher, link: RobotLink, text: str, now: float) -> List[Send]:
    """Feed one outbox message of the robot to the dispatcher; MessageError for one that is not a message.

    Messages whose sender is not the robot's agent (another agent sharing the topic) are ignored."""
    msg = parse_message(text)
    if msg.sender != link.name:
        return []
    if msg.receiver == SENDER:
        answered = link.answer(msg)
        if answered is not None:
            return d.reconcile(link.name, answered[0], answered[1], now)
        return d.robot_seen(link.name, now)
    p = describe(msg.content)
    if p.goal == "collectAndDeliverMail" and p.what == "receivedMission" and len(p.args) == 2:
        return d.mission_started(link.name, p.args[0], p.args[1], now)
    if p.goal == "batteryLow" and p.what in ("idle", "duringMission") and len(p.args) == 1:
        return d.charging(link.name, p.args[0], now)
    if p.goal == "goTo" and p.what == "arrived" and len(p.args) == 1:
        return d.arrived(link.name, p.args[0], now)
    if p.goal == "mailUpdate":
        if p.what == "gotMail" and len(p.args) == 1:
            return d.mail_collected(link.name, p.args[0], now)
        if p.what == "delivered" and len(p.args) == 1:
            return d.mail_delivered(link.name, p.args[0], now)
        if p.what == "missionComplete" and len(p.args) == 2:   # after `delivered`: a no-op unless that was missed
            return d.mail_delivered(link.name, p.args[1], now, sender=p.args[0])
        if p.what == "undocked":
            return d.charged(link.name, now)
        if p.what in ("failed", "missionFailed"):
            return d.mission_failed(link.name, f"reported {msg.content}", now)
        if p.what == "cliff":   # asl/mailbot.asl's Safety plans: the mission is abandoned at an edge
            return d.mission_failed(link.name, f"stopped at a cliff edge ({', '.join(p.args) or 'sensor'})", now,
                                    needs_person=True)
        if p.what == "setDown":
            return d.back_in_service(link.name, now)
    return d.robot_seen(link.name, now)


__all__ = ["MessageIds", "inbox_text", "RobotLink", "apply_outbox", "MessageError", "SENDER"]
