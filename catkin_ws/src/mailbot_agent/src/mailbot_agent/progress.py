"""Readable progress lines from the robot's outbox messages (the user interface, `make demo`).

asl/mailbot.asl broadcasts `GOAL(PLAN, ARGS...)` at the start of every plan and
`mailUpdate(WHAT, ...)` / `batteryLow(...)` at milestones. `describe` turns one message content
into a `Progress` (its level and text); `MissionWatch` follows one mission to its end. Contents are
read with the AgentSpeak parser, so nested terms are never picked apart by hand.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Optional, Tuple

from jasonpy import Message, MessageError, Struct, parse_message, wire
from jasonpy.syntax.terms import Term

MILESTONE, STEP, DETAIL = "milestone", "step", "detail"
LEVELS = (MILESTONE, STEP, DETAIL)

# (functor, first argument) -> (level, text with {0}, {1}... for the arguments after the first)
_TEMPLATES = {
    ("collectAndDeliverMail", "receivedMission"): (STEP, "mission received: collect mail at {0}, deliver it to {1}"),
    ("collectAndDeliverMail", "default"): (DETAIL, "mission {0} -> {1} waits (charging)"),
    ("collectMail", "goingToSender"): (STEP, "collecting mail at {0}"),
    ("collectMail", "alreadyHaveMail"): (STEP, "already have the mail from {0}"),
    ("collectMail", "default"): (DETAIL, "nothing to collect at {0}"),
    ("deliverMail", "goingToReceiver"): (STEP, "delivering mail to {0}"),
    ("deliverMail", "noMail"): (STEP, "no mail to deliver to {0}"),
    ("deliverMail", "default"): (DETAIL, "nothing to deliver to {0}"),
    ("mailUpdate", "gotMail"): (MILESTONE, "got the mail at {0}"),
    ("mailUpdate", "delivered"): (MILESTONE, "delivered to {0}"),
    ("mailUpdate", "missionComplete"): (MILESTONE, "mission complete: mail from {0} delivered to {1}"),
    ("mailUpdate", "docked"): (MILESTONE, "docked at {0}: charging"),
    ("mailUpdate", "undocked"): (MILESTONE, "undocked: battery charged"),
    ("mailUpdate", "resumingMission"): (MILESTONE, "resuming the mission: collect at {0}, deliver to {1}"),
    ("batteryLow", "duringMission"): (MILESTONE, "battery low: going to dock at {0}"),
    ("batteryLow", "idle"): (MILESTONE, "battery low: going to dock at {0}"),
    ("batteryLow", "noDockKnown"): (MILESTONE, "battery low, but no dock station is known"),
    ("chargeBattery", "goingToDock"): (STEP, "going to the dock at {0}"),
    ("chargeBattery", "undock"): (STEP, "battery full: undocking"),
    ("chargeBattery", "default"): (DETAIL, "charging"),
    ("goTo", "setDestination"): (STEP, "heading for {0}"),
    ("goTo", "changeDestination"): (STEP, "heading for {0} (was {1})"),
    ("goTo", "arrived"): (STEP, "arrived at {0}"),
    ("goTo", "wait"): (STEP, "waiting at a post: another robot holds the way to {0}"),
    ("goTo", "behind"): (STEP, "turning around towards {0}"),
    ("goTo", "forward"): (DETAIL, "straight on towards {0}"),
    ("goTo", "turn"): (STEP, "turning {1} towards {0}"),
    ("goTo", "watchdogOverflow"): (STEP, "no post point for {1} tries: moving on to find one (going to {0})"),
    ("goTo", "betweenPosts"): (STEP, "between post points: following the line to the next (going to {0})"),
    ("goTo", "default"): (DETAIL, "waiting for directions to {0} (try {1})"),
    ("followPath", "atPostPoint"): (STEP, "at post point {0}"),
    ("followPath", "center"): (DETAIL, "following the line"),
    ("followPath", "creep"): (DETAIL, "the line ended: driving on to the post point"),
    ("followPath", "lost"): (DETAIL, "line lost: searching"),
    ("followPath", "across"): (DETAIL, "line across the sensor: correcting left"),
    ("followPath", "correct"): (DETAIL, "correcting {0}"),
    ("followPath", "default"): (DETAIL, "waiting for the line sensor"),
    ("followPath", "lifted"): (DETAIL, "lifted: stopped until set down"),
    ("followPath", "blocked"): (STEP, "obstacle ahead: stopped"),
    ("waitForWay", "waiting"): (DETAIL, "waiting for the way to clear ({0} s)"),
    ("waitForWay", "clear"): (STEP, "the way is clear after {0} s: going on"),
    ("mailUpdate", "blocked"): (MILESTONE, "blocked on the way to {0}: waiting for the way to clear"),
    ("cliffAhead", "backingOff"): (STEP, "cliff under the {0} sensor: backing off"),
    ("mailUpdate", "cliff"): (MILESTONE, "stopped at a cliff edge ({0} sensor): mission abandoned, "
                                         "the robot needs a person"),
    ("mailUpdate", "failed"): (MILESTONE, "mission failed ({0}): given up, the mail is still to deliver"),
    ("mailUpdate", "lifted"): (MILESTONE, "lifted: everything stopped until set down"),
    ("mailUpdate", "setDown"): (MILESTONE, "set down: going on"),
    # asl/mailbot_feedback.asl's failure plans (action feedback)
    ("goTo", "turnFailed"): (STEP, "turning {1} towards {0} failed ({2}): trying once more"),
    ("goTo", "actionFailed"): (STEP, "an action on the way to {0} failed ({1}): going on"),
    ("retryTurn", "again"): (DETAIL, "turning {0} again"),
    ("mailUpdate", "turnFailedTwice"): (MILESTONE, "turning {0} failed twice ({1}): going on"),
    ("mailUpdate", "stationFailed"): (MILESTONE, "station({0}) at {1} failed ({2}): trying again"),
    ("chargeBattery", "actionFailed"): (STEP, "an action while charging failed ({0}): trying again"),
}


@dataclass(frozen=True)
class Progress:
    level: str
    text: str
    goal: str                 # the content's functor, e.g. mailUpdate
    what: str                 # its first argument, e.g. delivered
    args: Tuple[str, ...]     # the arguments after the first, as printed


def describe(content: Term) -> Progress:
    """The progress line for one message content; unknown contents are shown as they are (level step)."""
    if type(content) is Struct and content.args:
        what = str(content.args[0])
        rest = tuple(str(a) for a in content.args[1:])
        template = _TEMPLATES.get((content.functor, what))
        if template is not None:
            level, text = template
            try:
                return Progress(level, text.format(*rest), content.functor, what, rest)
            except IndexError:  # a known plan name with fewer arguments than expected
                pass
        return Progress(STEP, f"robot: {content}", content.functor, what, rest)
    name = content.functor if type(content) is Struct else str(content)
    return Progress(STEP, f"robot: {content}", name, "", ())


def describe_message(text: str) -> Progress:
    """describe() of an outbox string; raises MessageError for one that is not a Jason message."""
    return describe(parse_message(text).content)


def shown(progress: Progress, level: str) -> bool:
    """Whether a line is printed at this verbosity (milestone < step < detail)."""
    return LEVELS.index(progress.level) <= LEVELS.index(level)


def wall_stamp(t: Optional[float] = None) -> str:
    t = time.time() if t is None else t
    return time.strftime("%H:%M:%S", time.localtime(t)) + f".{int(t * 1000) % 1000:03d}"


def sim_stamp(seconds: float) -> str:
    return f"t={seconds:8.2f}s"


def format_line(stamp: str, progress: Progress) -> str:
    return f"[{stamp}] {progress.text}"


class MissionWatch:
    """Follows one collect-and-deliver mission through its milestones."""

    def __init__(self, sender: str, receiver: str) -> None:
        self.sender, self.receiver = sender, receiver
        self.delivered = False
        self.complete = False
        self.failed: Optional[str] = None   # the reason of a mailUpdate(failed, REASON): the mission ended undelivered

    def feed(self, progress: Progress) -> bool:
        """Take one progress item; True once the mission is complete."""
        if progress.goal == "mailUpdate":
            if progress.what == "delivered" and progress.args == (self.receiver,):
                self.delivered = True
            elif progress.what == "missionComplete" and progress.args == (self.sender, self.receiver):
                self.delivered = self.complete = True
            elif progress.what == "failed" and not self.complete:
                self.failed = ", ".join(progress.args) or "no reason given"
        return self.complete

    @property
    def ended(self) -> bool:
        """Complete, or given up by the robot."""
        return self.complete or self.failed is not None


def mission_messages(sender: str, receiver: str, dock: str, first_id: int = 1) -> Tuple[str, str]:
    """What the user interface sends, as sender `user` (paper section 5.5): the dock, then the mission.

    WireError for a post name the agent would not read as that atom (`Lab` would be a variable)."""
    tell = Message("tell", "user", "BROADCAST", wire.literal("dockStation", dock), f"m{first_id}")
    achieve = Message("achieve", "user", "BROADCAST", wire.literal("collectAndDeliverMail", sender, receiver),
                      f"m{first_id + 1}")
    return str(tell), str(achieve)


__all__ = ["Progress", "describe", "describe_message", "shown", "wall_stamp", "sim_stamp", "format_line",
           "MissionWatch", "mission_messages", "MessageError", "MILESTONE", "STEP", "DETAIL", "LEVELS"]
