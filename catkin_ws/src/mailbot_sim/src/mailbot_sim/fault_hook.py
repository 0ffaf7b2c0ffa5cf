"""Faults asked for while the simulator runs (the `sim/fault` topic): a pulled cable, a camera gone.

`mailbot_sim.faults` holds the faults a trial plans before it starts; these are the ones an
integration test triggers mid-mission, when it sees the robot where it wants it, on the real graph:

    {kind: cable, lasts: 3}     the Create's serial cable pulled (the pty closed), plugged back in after 3 sim s
    {kind: camera, lasts: 5}    no camera frames for 5 sim s

Durations are in simulated seconds, as everything else in the world.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Set, Tuple

import yaml

KINDS = ("cable", "camera")


class FaultRequestError(ValueError):
    """A fault request the simulator refuses (the node logs it and goes on)."""


@dataclass(frozen=True)
class FaultRequest:
    kind: str
    lasts: float


def parse_fault_request(text: str) -> FaultRequest:
    """`{kind: cable, lasts: 3}` -> FaultRequest; FaultRequestError saying what is wrong otherwise."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise FaultRequestError(f"not YAML: {exc}") from None
    if not isinstance(data, dict):
        raise FaultRequestError(f"expected a mapping {{kind: cable|camera, lasts: SECONDS}}, got {text!r}")
    unknown = sorted(set(map(str, data)) - {"kind", "lasts"})
    if unknown:
        raise FaultRequestError(f"unknown key {unknown[0]!r} (expected kind, lasts)")
    kind = data.get("kind")
    if kind not in KINDS:
        raise FaultRequestError(f"kind {kind!r} is not one of {', '.join(KINDS)}")
    lasts = data.get("lasts")
    if isinstance(lasts, bool) or not isinstance(lasts, (int, float)) or not math.isfinite(lasts) or lasts <= 0:
        raise FaultRequestError(f"lasts must be a positive number of seconds, not {lasts!r}")
    return FaultRequest(kind, float(lasts))


@dataclass
class _Active:
    request: FaultRequest
    since: float
    until: float


class FaultSchedule:
    """The faults in force; the node asks it each tick what changed and whether the camera gives a frame."""

    def __init__(self) -> None:
        self._active: List[_Active] = []
        self._on: Set[str] = set()      # kinds whose start the node has been told and not yet their end

    def start(self, request: FaultRequest, now: float) -> None:
        """A second request of a kind in force extends it, it does not stack."""
        self._active = [a for a in self._active if a.request.kind != request.kind]
        self._active.append(_Active(request, now, now + request.lasts))

    def _in_force(self, kind: str, now: float) -> bool:
        return any(a.request.kind == kind and a.since <= now < a.until for a in self._active)

    def camera_gives_frame(self, now: float) -> bool:
        return not self._in_force("camera", now)

    def changes(self, now: float) -> List[Tuple[str, bool]]:
        """(kind, True) for each fault that begins at `now`, (kind, False) for each that ends."""
        out = []
        for kind in KINDS:
            on = self._in_force(kind, now)
            if on != (kind in self._on):
                out.append((kind, on))
                (self._on.add if on else self._on.discard)(kind)
        self._active = [a for a in self._active if now < a.until]
        return out
