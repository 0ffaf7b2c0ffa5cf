"""postPoint(CURRENT,PREVIOUS) from the QR codes seen (paper section 5.3).

PREVIOUS is `unknown` until a second post has been seen and changes only when the current post
changes; codes that do not mark a post of the map are ignored.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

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
