"""SAVI ROS BDI's loop without ROS: perception queue, filtered inbox, and the agent architecture between them.

The reasoner node (nodes/reasoner.py) only wires topics to this module, so everything that decides
what the agent sees and what leaves it is here and unit-tested without a master:

* `PerceptionQueue`: perception messages arrive from several nodes at their own rates (the sensor
  node at 10 Hz, the battery translator, the navigator). Each reasoning cycle takes every message
  that arrived since the previous cycle; their literals together are that cycle's percepts (so a
  sensor that did not publish since the last cycle is not perceived: SAVI's semantics, which the
  paper's section 8.2 discusses). With nothing arrived, `take` blocks until something does or the
  queue is closed: no spinning. It also says how many messages a cycle took and how long the first
  of them had waited, which is what tells whether the agent kept up with its sensors.
* `PerceptionReader`: a perception message is a line of ground literals (`jasonpy.wire`, the
  agent's own parser); one that is not is refused whole, with a warning saying why.
* `Inbox`: messages for `BROADCAST` or the agent's name, from trusted senders, parsed; the rest is
  dropped (untrusted senders and malformed strings with a warning).
* `SaviArchitecture`: an action is published and reported successful at once; `.send` and
  `.broadcast` publish the message text.
* `SaviLoop`: one cycle = take perceptions, run Jason's reasoning cycle, report its wall-clock length
  (`performance_message`: the `reasoningPerformance` text). While external events, accepted mail or
  action feedback are still queued after a cycle, the next one runs without waiting for a perception
  (and without a belief update), as Jason's own loop does: the agent keeps up with its triggers.
"""
from __future__ import annotations

import json
import logging
import threading
import time
from collections import deque
from dataclasses import dataclass
from typing import Callable, Deque, Dict, Iterable, List, Optional, Sequence, Set, Tuple

from jasonpy import Agent, AgentArchitecture, Message, MessageError, Struct, parse_message
from jasonpy import wire

_log = logging.getLogger("mailbot_agent.savi")

Warn = Callable[[str], None]
BROADCAST = "BROADCAST"


class PerceptionReader:
    """Perception messages -> their literals, each distinct text read once (sensors repeat themselves).

    A message that is not a line of ground literals gives none, and is warned about once per text:
    a sensor that keeps sending the same bad line at 10 Hz must not flood the log. The literals'
    printed texts (for CycleReport) are made only when asked, after the cycle has acted.
    """

    MAX_CACHED = 10000

    def __init__(self, warn: Warn = _log.warning) -> None:
        self.warn = warn
        self._cache: Dict[str, Tuple[Struct, ...]] = {}
        self._printed: Dict[str, Tuple[str, ...]] = {}
        self._warned: Set[str] = set()
        self.refused = 0

    def literals(self, text: str) -> Tuple[Struct, ...]:
        got = self._cache.get(text)
        if got is not None:
            return got
        try:
            got = wire.parse_line(text)
        except wire.WireError as err:
            self.refused += 1
            if len(self._warned) < self.MAX_CACHED and text not in self._warned:
                self._warned.add(text)
                self.warn(f"perceptions: message refused: {err} (warned once per message)")
            return ()
        if len(self._cache) < self.MAX_CACHED:
            self._cache[text] = got
        return got

    def printed(self, text: str) -> Tuple[str, ...]:
        """Each of the message's literals as the agent prints it (none for a refused message)."""
        got = self._printed.get(text)
        if got is None:
            lits = self._cache.get(text)
            if lits is None:   # refused (already counted and warned), or past MAX_CACHED
                try:
                    lits = wire.parse_line(text)
                except wire.WireError:
                    lits = ()
            got = tuple(str(lit) for lit in lits)
            if len(self._printed) < self.MAX_CACHED:
                self._printed[text] = got
        return got


@dataclass(frozen=True)
class Batch:
    """What one take hands to a cycle."""
    texts: List[str]              # the messages the cycle perceives
    arrived: int                  # perception messages that arrived since the previous take
    oldest_age: float             # s the first of those had waited at the take (queue's clock)


class PerceptionQueue:
    """Perception messages from any number of threads; `take()` drains them all at once, in arrival order.

    `clock` stamps arrivals (the node gives ROS time, so ages compare with the bag's periods).
    """

    def __init__(self, clock: Callable[[], float] = time.monotonic) -> None:
        self.clock = clock
        self._items: Deque[Tuple[float, str]] = deque()   # (arrival time, text)
        self._cond = threading.Condition()
        self._closed = False
        self._woken = False

    def put(self, text: str, source: str = "", notify: bool = True) -> None:
        """Queue one message; `source` (its publisher) matters only to LatchedPerceptions.

        notify=False leaves a waiting `take`/`wait` asleep: the caller runs the cycle itself
        (SaviLoop.offer), and a thread woken for nothing would compete with it for the GIL.
        """
        with self._cond:
            now = self.clock()
            self._remember(source, now, text)
            self._items.append((now, text))
            if notify:
                self._cond.notify()

    def notify(self) -> None:
        """Wake a waiting `take`/`wait` for what is queued (after a put with notify=False)."""
        with self._cond:
            self._cond.notify()

    def _remember(self, source: str, now: float, text: str) -> None:
        """Hook for LatchedPerceptions: what else to keep of an arrival."""

    def _perceived(self, now: float) -> List[str]:
        """What a cycle taking now perceives: every message since the last take."""
        return [text for _, text in self._items]

    def close(self) -> None:
        """Wake a blocked `take` for good (shutdown); later takes return None at once."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()

    def wake(self) -> None:
        """End a blocked `take` now with None (something else than a perception needs a cycle)."""
        with self._cond:
            self._woken = True
            self._cond.notify_all()

    @property
    def closed(self) -> bool:
        return self._closed

    def __len__(self) -> int:
        return len(self._items)

    def take(self, timeout: Optional[float] = None) -> Optional[List[str]]:
        """Every message queued since the last take (waiting for one if there is none).

        Returns None when closed, when woken (`wake`), or when `timeout` (seconds) passes with nothing queued.
        """
        batch = self.take_batch(timeout)
        return None if batch is None else batch.texts

    def wait(self, timeout: Optional[float] = None) -> bool:
        """Wait, taking nothing, until a message is queued, the queue is closed or woken, or `timeout`
        passes; a wake is used up. Whether messages are queued."""
        with self._cond:
            self._wait_locked(timeout)
            return bool(self._items)

    def _wait_locked(self, timeout: Optional[float]) -> None:
        if not self._items and not self._closed and not self._woken:
            self._cond.wait_for(lambda: self._items or self._closed or self._woken, timeout)
        self._woken = False

    def take_batch(self, timeout: Optional[float] = None) -> Optional[Batch]:
        """As `take`, with how many messages arrived and how long the oldest of them waited."""
        with self._cond:
            self._wait_locked(timeout)
            if self._closed or not self._items:
                return None
            now = self.clock()
            batch = Batch(self._perceived(now), len(self._items), max(0.0, now - self._items[0][0]))
            self._items.clear()
            return batch


class LatchedPerceptions(PerceptionQueue):
    """Per-sensor latched perceptions: each cycle perceives every publisher's latest message.

    An option, not SAVI's default. Under SAVI's semantics a cycle perceives only the messages that
    arrived since the previous one, so with the sensor node and the battery translator publishing
    at 10 Hz each, cycles alternate between seeing only the line and only the battery, and a
    path-following goal re-selected every other cycle can lock onto the cycles without the line
    (the paper's section 8.2 names this weak spot). Here a cycle still waits for something new, but
    then perceives the newest message of every publisher that is younger than `max_age` seconds,
    so a sensor that stops publishing (or a post point left behind) drops out within `max_age`.
    """

    def __init__(self, max_age: float, clock: Callable[[], float] = time.monotonic) -> None:
        super().__init__(clock)
        if max_age <= 0:
            raise ValueError(f"max_age must be positive, not {max_age}")
        self.max_age = max_age
        self._latest: dict = {}   # source -> (arrival time, text); dicts keep first-seen order

    def _remember(self, source: str, now: float, text: str) -> None:
        self._latest[source] = (now, text)

    def _perceived(self, now: float) -> List[str]:
        """The latest fresh message of each publisher (a take still waits for something new)."""
        return [text for t, text in self._latest.values() if now - t <= self.max_age]


class Inbox:
    """Incoming message strings, checked on arrival; the agent's check_mail drains the accepted ones."""

    def __init__(self, agent_name: str, trusted_senders: Iterable[str], warn: Warn = _log.warning,
                 debug: Warn = _log.debug) -> None:
        self.agent_name = agent_name
        self.trusted = frozenset(trusted_senders)
        self.warn = warn
        self.debug = debug
        self._items: Deque[Message] = deque()
        self._lock = threading.Lock()
        self.dropped = 0

    def accept(self, text: str) -> Optional[Message]:
        """The message if the agent should get it, else None (logged when it is a mistake)."""
        try:
            m = parse_message(text)
        except MessageError as err:
            self.warn(f"inbox: dropping malformed message: {err}")
            return None
        if m.receiver not in (BROADCAST, self.agent_name):
            self.debug(f"inbox: ignoring message for '{m.receiver}' (this agent is '{self.agent_name}'): {text}")
            return None
        if m.sender not in self.trusted:
            self.warn(f"inbox: dropping message from untrusted sender '{m.sender}' "
                      f"(trusted: {', '.join(sorted(self.trusted)) or 'none'}): {text}")
            return None
        return m

    def put(self, text: str) -> bool:
        m = self.accept(text)
        with self._lock:
            if m is None:
                self.dropped += 1
                return False
            self._items.append(m)
        return True

    def __len__(self) -> int:
        return len(self._items)

    def drain(self) -> List[Message]:
        with self._lock:
            out = list(self._items)
            self._items.clear()
        return out


class SaviArchitecture(AgentArchitecture):
    """The agent's seam to ROS as SAVI has it: percepts handed in per cycle, actions succeed on publish."""

    def __init__(self, inbox: Inbox, publish_action: Callable[[str], None],
                 publish_outbox: Callable[[str], None], info: Warn = _log.info) -> None:
        self.inbox = inbox
        self.publish_action = publish_action
        self.publish_outbox = publish_outbox
        self.info = info
        self.percepts: Optional[List[Struct]] = None
        self.mail: List[Message] = []
        self.acted: List[str] = []     # this cycle's actions and messages out, for its CycleReport
        self.sent: List[str] = []
        self.outcomes: list = []       # actions completed or failed from outside (feedback mode)
        self.wake: Callable[[], None] = lambda: None   # set by SaviLoop: ends its wait for perceptions

    def perceive(self):
        return self.percepts

    def check_mail(self) -> list:
        self.mail = self.inbox.drain()
        return self.mail

    def act(self, action) -> None:
        text = str(action.term)
        self.acted.append(text)
        self.publish_action(text)
        self.agent.action_feedback(action, True)

    def feedback_waiting(self) -> bool:
        """Whether an action's outcome came from outside and waits for a cycle: never here, where
        every action succeeds within its own cycle (the next cycle resumes it, as in SAVI)."""
        return False

    def feedback_due_in(self) -> Optional[float]:
        """Seconds until a pending action times out (None: none can)."""
        return None

    def settle_feedback(self) -> None:
        """Before a cycle: hand the outcomes that came from outside to the agent (none here)."""

    def send(self, message: Message) -> None:
        text = str(message)
        self.sent.append(text)
        self.publish_outbox(text)

    def print_line(self, text: str) -> None:
        self.info(f"[{self.agent.name}] {text}")


@dataclass(frozen=True)
class CycleReport:
    """What one reasoning cycle saw and cost (for `reasoningPerformance` and the debug topic)."""
    cycle: int
    messages: int            # perception messages taken by this cycle
    percepts: Tuple[str, ...]
    mail: Tuple[str, ...]    # inbox messages taken (Jason handles one per cycle, the rest wait)
    actions: Tuple[str, ...]
    sent: Tuple[str, ...]
    ms: float
    # Whether the agent keeps up: perception messages that arrived since the previous cycle (with
    # LatchedPerceptions, not the same as `messages`), and how long the first of them had waited
    # when this cycle took them (None when none arrived: a cycle_while_busy cycle).
    arrived: int = 0
    oldest_age_ms: Optional[float] = None
    feedback: Tuple[str, ...] = ()   # actions that completed or failed before this cycle (feedback mode)


def rounded_ms(ms: Optional[float]) -> Optional[float]:
    return None if ms is None else round(ms, 3)


def performance_message(r: CycleReport) -> str:
    """A cycle's `reasoningPerformance` text: JSON, so that the bare length older nodes published
    (``0.084``) still reads as a number and the perception fields can be told apart from their absence."""
    return json.dumps({"ms": rounded_ms(r.ms), "perceptions": r.arrived, "oldest_age_ms": rounded_ms(r.oldest_age_ms)})


class SaviLoop:
    """Runs the agent one cycle per batch of perception messages until the queue is closed."""

    def __init__(self, agent: Agent, perceptions: PerceptionQueue,
                 on_cycle: Optional[Callable[[CycleReport], None]] = None,
                 clock: Callable[[], float] = time.perf_counter, cycle_while_busy: bool = False,
                 reader: Optional[PerceptionReader] = None, keep_up: bool = True) -> None:
        if not isinstance(agent.arch, SaviArchitecture):
            raise TypeError("SaviLoop needs an agent built with a SaviArchitecture")
        self.agent = agent
        self.arch: SaviArchitecture = agent.arch
        self.perceptions = perceptions
        self.reader = reader if reader is not None else PerceptionReader(self.arch.inbox.warn)
        self.on_cycle = on_cycle
        self.clock = clock
        # Off (SAVI): a cycle runs only when perceptions arrive, so two triggering percepts taken by
        # one cycle leave the second event until the next perception (Jason handles one relevant
        # event per cycle). On (Jason's own agent loop): while the agent has events, intentions, mail
        # or action feedback to process, it cycles without waiting, with no belief update.
        self.cycle_while_busy = cycle_while_busy
        # On (the default): while what came from outside is still queued (external events, accepted
        # mail, action feedback), the next cycle runs at once, as in Jason's loop; its own subgoals
        # do not count, so a recursive program still cycles at its perceptions' pace. Off: SAVI,
        # where a second trigger taken by one cycle waits for the next perception.
        self.keep_up = keep_up
        self.arch.wake = perceptions.wake   # an action's status ends the wait for perceptions
        self._cycling = threading.Lock()    # one cycle at a time, in the loop's thread or in `offer`'s
        self.offer_max_ms = 1.0
        self._last_ms = 0.0

    def step(self, timeout: Optional[float] = None) -> Optional[CycleReport]:
        """One cycle (after waiting for perceptions, an action's status or its timeout); None if closed
        or timed out before any came. A cycle that `offer` ran in the meantime does not count."""
        end = None if timeout is None else time.monotonic() + timeout
        while True:
            with self._cycling:
                report = self._due_cycle()
            if report is not None or self.perceptions.closed:
                return report
            left = None if end is None else max(0.0, end - time.monotonic())
            if left == 0.0:
                return None
            due = self.arch.feedback_due_in()   # a pending action's timeout also ends the wait
            self.perceptions.wait(due if left is None else (left if due is None else min(left, due)))

    def _due_cycle(self) -> Optional[CycleReport]:
        """The cycle that is due now, run (holding `_cycling`), or None when none is."""
        if self.perceptions.closed:
            return None
        if (self.cycle_while_busy and self.busy()) or (self.keep_up and self.backlog()):
            return self._cycle_on(self.perceptions.take_batch(0))
        batch = self.perceptions.take_batch(0)
        if batch is not None:
            return self._cycle_on(batch)
        if self.arch.feedback_waiting():
            return self._cycle_on(None)
        return None

    def offer(self) -> Optional[CycleReport]:
        """Run the cycle the perception just queued in the calling thread (the subscriber's own),
        unless a cycle is running; then the loop's thread takes it after that one.

        Handing the perception to the loop's thread costs a second thread wake-up on the way from
        perception to action, which doubled the tail of the node's latency against a plain relay.
        Whatever is left for a further cycle (keep-up, busy cycling) goes back to the loop's thread.
        While cycles are slower than `offer_max_ms` they all stay in the loop's thread: a cycle in a
        subscriber's thread holds up that publisher's next messages in its socket, where they
        cannot join the next cycle's batch, and a slow agent would fall behind its sensors.
        """
        if self._last_ms > self.offer_max_ms or not self._cycling.acquire(blocking=False):
            return None
        try:
            batch = self.perceptions.take_batch(0) if not self.perceptions.closed else None
            report = None if batch is None else self._cycle_on(batch)
            if ((self.keep_up and self.backlog()) or (self.cycle_while_busy and self.busy())
                    or self.arch.feedback_waiting()):
                self.perceptions.wake()
            return report
        finally:
            self._cycling.release()

    def _cycle_on(self, batch: Optional[Batch]) -> CycleReport:
        if batch is None:
            return self.cycle(None)
        return self.cycle(batch.texts, batch.arrived, batch.oldest_age * 1000.0)

    def backlog(self) -> bool:
        """Whether something from outside waits for a cycle: an external event, mail, action feedback."""
        C = self.agent.C
        return bool(C.MB or len(self.arch.inbox) or self.arch.feedback_waiting()
                    or any(e.intention is None for e in C.E))

    def busy(self) -> bool:
        C = self.agent.C
        return bool(C.E or C.I or C.MB or C.FA or C.AI is not None or len(self.arch.inbox))

    def cycle(self, messages: Optional[Sequence[str]], arrived: Optional[int] = None,
              oldest_age_ms: Optional[float] = None) -> CycleReport:
        """One reasoning cycle on these perception messages (None: no belief update, as Jason's null).

        `arrived` defaults to the number of messages (a replay hands each cycle what it took).
        """
        literals: Optional[List[Struct]] = None
        if messages is not None:
            literals = []
            for text in messages:
                literals += self.reader.literals(text)
        self.arch.percepts = literals
        self.arch.settle_feedback()
        # Wall time on purpose: under /use_sim_time this is still the reasoning's own cost.
        start = self.clock()
        self.agent.reasoning_cycle()
        ms = (self.clock() - start) * 1000.0
        self._last_ms = ms
        arch = self.arch
        printed: List[str] = []
        for text in messages or ():   # after the cycle: not on the way from perception to action
            printed += self.reader.printed(text)
        report = CycleReport(self.agent.cycle, len(messages or ()), tuple(printed),
                             tuple(str(m) for m in arch.mail),
                             tuple(arch.acted), tuple(arch.sent), ms,
                             len(messages or ()) if arrived is None else arrived, oldest_age_ms,
                             tuple(str(o) for o in arch.outcomes))
        arch.mail, arch.acted, arch.sent, arch.outcomes = [], [], [], []
        if self.on_cycle is not None:
            self.on_cycle(report)
        return report

    def run(self) -> int:
        """Cycle until the perception queue is closed; returns the number of cycles run."""
        n = 0
        while self.step() is not None:
            n += 1
        return n


def build_agent(asl_path, agent_name: str, trusted_senders: Iterable[str], publish_action: Callable[[str], None],
                publish_outbox: Callable[[str], None], accept_plans: bool = False, warn: Warn = _log.warning,
                info: Warn = _log.info, debug: Warn = _log.debug,
                clock: Callable[[], float] = time.monotonic) -> Agent:
    """The agent program loaded behind a SaviArchitecture; raises AslSyntaxError / OSError as Agent.from_file.

    `clock` (s) times `.wait` and `.at`: the wall clock on the robot, the simulated one in lockstep,
    where a `.wait(1000)` on the wall clock lasted however much sim time the machine stepped in a
    second of its own, so that the same seed gave another run each time (fleet trials)."""
    inbox = Inbox(agent_name, trusted_senders, warn, debug)
    arch = SaviArchitecture(inbox, publish_action, publish_outbox, info)
    return Agent.from_file(asl_path, name=agent_name, arch=arch, accept_plans=accept_plans, clock=clock)
