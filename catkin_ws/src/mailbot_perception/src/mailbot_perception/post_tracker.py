"""postPoint(CURRENT,PREVIOUS) from the QR codes seen (paper section 5.3).

PREVIOUS is `unknown` until a second post has been seen and changes only when the current post
changes; codes that do not mark a post of the map are ignored.

A respawned sensor node resumes where the one before it was (`state` / `resume`): a tracker that
started again from nothing would say PREVIOUS `unknown` at the next post, and the navigator, not
knowing which way the robot came, would send it straight on where the route turns.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Optional

from jasonpy import wire

from .maps import Map

UNKNOWN = "unknown"


@dataclass(frozen=True)
class PostPoint:
    current: str
    previous: str = UNKNOWN

    @property
    def literal(self) -> str:
        """`postPoint(CURRENT,PREVIOUS)`; WireError for a post name that is not an atom."""
        return str(wire.literal("postPoint", self.current, self.previous))


class PostTracker:
    def __init__(self, map_: Map) -> None:
        self.map = map_
        self.current: Optional[str] = None
        self.previous: str = UNKNOWN

    def see(self, qr_text: str) -> Optional[PostPoint]:
        """The post point for a decoded code, or None when the code marks no post of the map."""
        post = self.map.post_for_qr(qr_text)
        if post is None:
            return None
        if post.name != self.current:
            if self.current is not None:
                self.previous = self.current
            self.current = post.name
        return PostPoint(self.current, self.previous)

    def state(self) -> Optional[Dict[str, str]]:
        """What a successor needs to go on: None before the first post."""
        return None if self.current is None else {"current": self.current, "previous": self.previous}

    def resume(self, state: Any) -> PostPoint:
        """Go on from a predecessor's `state()`; ValueError saying why for one this map cannot have."""
        if not isinstance(state, dict) or set(state) != {"current", "previous"}:
            raise ValueError(f"expected {{current: POST, previous: POST|unknown}}, got {state!r}")
        current, previous = state["current"], state["previous"]
        if current not in self.map.posts:
            raise ValueError(f"current post {current!r} is not a post of map '{self.map.name}'")
        if previous != UNKNOWN and previous not in self.map.posts:
            raise ValueError(f"previous post {previous!r} is not a post of map '{self.map.name}'")
        self.current, self.previous = current, previous
        return PostPoint(current, previous)
