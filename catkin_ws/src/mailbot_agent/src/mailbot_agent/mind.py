"""The reasoner's mind on a topic, and back: when to publish it, as what, and how a reader rebuilds it.

The agent's mind is `jasonpy.mind`'s data. The reasoner node publishes it on `~mind` (JSON in a
std_msgs/String), one message per `1 / rate` s at most, taken after a cycle, and at once when asked
on `~mind_request`. So that a bag of a whole mission stays small, most messages are diffs:

    {"seq": 41, "cycle": 220, "keyframe": true,  "mind": {...the whole mind...}}
    {"seq": 42, "cycle": 226, "keyframe": false, "diff": {...jasonpy.mind.diff against seq 41...}}
    {"seq": 43, ..., "keyframe": true, "mind": {...}, "request": "TAG"}     the answer to a request

A keyframe comes every `keyframe_every` messages and answers every request (with the request's
text as `request`), so a reader that joins late, or a bag cut anywhere, is whole again within
`keyframe_every` messages. `MindTrack` is that reader: messages in, the current mind out.

On the reasoning thread the mind costs a lock around each cycle and, after it, one comparison
(`after_cycle`: is a message due?); the capture between two cycles (references to the agent's
terms), the rendering, the diff and the JSON (`capture_now`, `encode`) are for another thread
(bench/bench_mind.py measures both sides).
"""
from __future__ import annotations

import json
import math
import threading
import time
from typing import Callable, Iterable, Optional, Tuple

from jasonpy import mind as jmind
from jasonpy.mind import Capture, Mind, MindReader

DEFAULT_RATE_HZ = 2.0
DEFAULT_KEYFRAME_EVERY = 20


class MindPublisher:
    """The mind of one agent as ~mind messages: throttled captures, keyframes and diffs, requests."""

    def __init__(self, agent, rate_hz: float = DEFAULT_RATE_HZ, keyframe_every: int = DEFAULT_KEYFRAME_EVERY,
                 clock: Callable[[], float] = time.monotonic) -> None:
        if isinstance(rate_hz, bool) or not (isinstance(rate_hz, (int, float)) and math.isfinite(rate_hz)
                                             and rate_hz >= 0):
            raise ValueError(f"~mind_rate must be a number of Hz >= 0 (0: only on request), not {rate_hz!r}")
        if isinstance(keyframe_every, bool) or not (isinstance(keyframe_every, int) and keyframe_every >= 1):
            raise ValueError(f"~mind_keyframe must be a whole number >= 1, not {keyframe_every!r}")
        self.reader = MindReader(agent)
        self.period = 1.0 / rate_hz if rate_hz > 0 else math.inf
        self.keyframe_every = keyframe_every
        self.clock = clock
        self._due = -math.inf if self.period != math.inf else math.inf
        self._seq = 0
        self._last: Optional[Mind] = None
        self._since_keyframe = 0
        self._encoding = threading.Lock()
        # A request is answered from its subscriber's thread, at once, also while the agent waits for
        # perceptions; this lock keeps it from reading the agent in the middle of a cycle.
        self._cycling = threading.Lock()
        cycle = agent.reasoning_cycle

        def guarded_cycle() -> None:
            with self._cycling:
                cycle()

        agent.reasoning_cycle = guarded_cycle

    def after_cycle(self) -> bool:
        """On the reasoning thread, after a cycle: whether a message is due (then `capture_now`,
        from the publisher's thread: the reasoning thread only pays for this test and the lock)."""
        now = self.clock()
        if now < self._due:          # the common case, kept to one comparison (inf: never due)
            return False
        # due again one period on; after a pause (no cycles) the next one is a full period away
        self._due = now + self.period if now - self._due >= self.period else self._due + self.period
        return True

    def capture_now(self) -> Capture:
        """From any thread: the mind between two cycles (waits for a running cycle to end)."""
        with self._cycling:
            return self.reader.capture()

    def encode(self, capture: Capture, keyframe: bool = False, request: Optional[str] = None) -> str:
        """The ~mind text of a capture: a keyframe when due or asked for, else the diff against the last."""
        with self._encoding:
            mind = self.reader.render(capture)
            self._seq += 1
            keyframe = keyframe or request is not None or self._last is None \
                or self._since_keyframe + 1 >= self.keyframe_every
            if keyframe:
                msg = {"seq": self._seq, "cycle": mind["cycle"], "keyframe": True, "mind": mind}
                self._since_keyframe = 0
            else:
                msg = {"seq": self._seq, "cycle": mind["cycle"], "keyframe": False,
                       "diff": jmind.diff(self._last, mind)}
                self._since_keyframe += 1
            if request is not None:
                msg["request"] = request
            self._last = mind
            return json.dumps(msg, separators=(",", ":"))


class MindMessageError(ValueError):
    """A ~mind message that is not one (not JSON, or without seq/cycle/keyframe)."""


class MindTrack:
    """A reader of ~mind messages: the mind they describe, once a keyframe has come."""

    def __init__(self) -> None:
        self.mind: Optional[Mind] = None
        self.seq: Optional[int] = None
        self.gaps = 0          # diffs whose base was missing (waited for the next keyframe)

    @staticmethod
    def parse(text: str) -> dict:
        try:
            msg = json.loads(text)
            int(msg["seq"]), bool(msg["keyframe"]), int(msg["cycle"])
        except (ValueError, TypeError, KeyError) as err:
            raise MindMessageError(f"not a mind message ({type(err).__name__}: {err}): {text[:80]!r}") from None
        return msg

    def feed(self, text: str) -> bool:
        """Take one message; True when we now have the mind it describes."""
        return self.take(self.parse(text))

    def take(self, msg: dict) -> bool:
        seq = int(msg["seq"])
        if msg["keyframe"]:
            self.mind, self.seq = msg["mind"], seq
            return True
        if self.mind is None or self.seq is None or seq != self.seq + 1:
            if self.mind is not None:
                self.gaps += 1
            self.mind, self.seq = None, None     # a diff against what we do not have
            return False
        self.mind, self.seq = jmind.apply(self.mind, msg["diff"]), seq
        return True


def mind_at_cycle(texts: Iterable[str], cycle: Optional[int] = None) -> Tuple[Optional[Mind], int]:
    """The mind of the last message whose cycle is <= `cycle` (of the last message if None), and
    how many messages were read; None when no keyframe came before it."""
    track = MindTrack()
    n = 0
    for text in texts:
        msg = track.parse(text)
        if cycle is not None and msg["cycle"] > cycle:
            break
        n += 1
        track.take(msg)
    return track.mind, n
