"""The navigator's side of traffic management: the next edge is asked for before its direction is sent.

Several robots share single-lane tapes, so before the navigator tells its agent which way to leave a
post it asks the traffic manager (mailbot_service.traffic) for the edge to the next post of its route
and that post. Granted, the direction goes out as without traffic; refused, the agent perceives
``direction(DEST,wait)`` (it stops and waits, asl/mailbot.asl) and the next post point asks again; a
route the manager chose instead (round a deadlock, or backing off to a free post) is followed. At the
destination, or with none, the robot just holds the post it stands on.

No U-turn where the post has other branches: the agent turns `behind` as turn(left), which stops at
the first tape counter-clockwise, so at a junction the robot would leave on a branch it holds no
grant for and meet whoever holds it (fleet demo, tunnels map: t26 from t25 went to t36). The gate
goes round instead when the map allows. A U-turn it must make (the manager's back-off or way round
starts back where the robot came from) is sent as `right` when turn(right) finds the way back first
and turn(left) would not (a branch on the left only). Without traffic the navigator's way is unchanged.

A robot standing on a post (it arrived, it waits, or it has no destination) may no longer see the
post's code (the camera looks ahead of the wheels), so no post point comes to answer. Its agent,
given a new mission there, perceives no direction, and after some 0.6 s (the post point's and the
last direction's latch gone) the `goTo(betweenPosts)` plan drives it on along the tape, with no grant
(fleet bench: counted as `unasked` moves). `again()` answers the last post point again while the
robot stands on it, asking the manager with the destination the navigator has now; the navigator
node calls it on its own `~again_period` timer (0.1 s, only with `~traffic`), and the lockstep runner
at the same period. It answers only when no post point came since its last call (while the code is
in view the post points ask already) and never once the robot was let go.

The question itself is a callable (the node's service client), so this core needs no ROS.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional, Tuple

from .navigation import WAIT, Direction, Navigator, UnknownPost, parse_post_point, plan_route, turn_that_reaches
from .post_tracker import UNKNOWN


@dataclass(frozen=True)
class Grant:
    """The traffic manager's answer: go to `next` (on `route` when the manager chose the way) or wait."""
    granted: bool
    next: str = ""
    route: Tuple[str, ...] = ()
    reason: str = ""


# (at, next, destination) -> Grant; next "" asks only to hold `at`
Reserve = Callable[[str, str, str], Grant]


class TrafficGate:
    """The navigator's side: `on_post_point` answers each post point (asking the manager first), and
    `again()`, run on its own `~again_period` timer (the navigator node's, 0.1 s; the lockstep runs it
    at the same period), answers the last one again while the robot stands on that post."""

    def __init__(self, navigator: Navigator, reserve: Reserve) -> None:
        self.nav = navigator
        self.reserve = reserve
        self.held: Optional[Tuple[str, str, str]] = None   # (at, next, destination) last granted
        self.last: Optional[Grant] = None                  # the manager's last answer (for the log)
        self.standing_on: Optional[str] = None   # the post point answered last, while the robot stays on it
        self._fresh = False                      # a post point was answered since the last again()

    def on_post_point(self, text: str) -> Direction:
        """The direction to send for a `postPoint` message; WireError / UnknownPost as Navigator's."""
        answer = self._answer(text)
        self._fresh = True
        # arrived, waiting, or no destination: it stays on the post; told a way on, it leaves
        stays = answer.direction in ("arrived", WAIT) or len(answer.route) < 2
        self.standing_on = text if stays else None
        return answer

    def again(self) -> Optional[Direction]:
        """The last post point answered again, if the robot still stands on it and no post point came
        since the last call; None otherwise (nothing to send). A new destination is asked for, a
        refused request asked again (granted, the robot is let go and this answers no more)."""
        fresh, self._fresh = self._fresh, False
        if fresh or self.standing_on is None:
            return None
        answer = self.on_post_point(self.standing_on)
        self._fresh = False
        return answer

    def _answer(self, text: str) -> Direction:
        current, previous = parse_post_point(text)
        answer = self._no_u_turn_at_a_junction(current, previous, self.nav.direction(current, previous))
        destination = "" if answer.destination == UNKNOWN else answer.destination
        if answer.direction == "arrived" or len(answer.route) < 2:
            self._ask(current, "", destination)
            return answer
        grant = self._ask(current, answer.route[1], destination)
        if grant is None:
            return Direction(answer.destination, WAIT, answer.route)
        if grant.next != answer.route[1]:          # the manager sent it another way: follow that
            answer = self.nav.direction(current, previous)
            answer = self._one_turn(current, previous, answer) or answer   # no single turn: behind all the same
        return answer

    def _one_turn(self, current: str, previous: str, answer: Direction) -> Optional[Direction]:
        """`answer`, with a U-turn at a junction as the one turn that reaches the way back: behind
        (turn(left)) when it does, right when turn(right) does; None when neither does."""
        if (answer.direction != "behind" or len(self.nav.map.neighbours(current)) < 2
                or previous not in self.nav.map.posts):   # the first post: behind by its code's facing
            return answer
        turn = turn_that_reaches(self.nav.map, previous, current, answer.route[1])
        if turn == "right":
            return Direction(answer.destination, "right", answer.route)
        return answer if turn == "left" else None

    def _no_u_turn_at_a_junction(self, current: str, previous: str, answer: Direction) -> Direction:
        """`answer`, or a way from `current` that does not go back to `previous` when `answer` turns
        behind at a post with more than one tape (a dead end's U-turn finds its only tape)."""
        one = self._one_turn(current, previous, answer)
        if one is not None:
            return one
        try:
            route = plan_route(self.nav.map, current, answer.destination, avoid=[previous])
        except UnknownPost:      # the way back is the only one: turn behind all the same
            return answer
        self.nav.follow(route)
        return self.nav.direction(current, previous)

    def _ask(self, at: str, nxt: str, destination: str) -> Optional[Grant]:
        """The grant for at -> nxt, asked only when it is not the one held; None when refused."""
        if self.held == (at, nxt, destination):
            return self.last
        grant = self.reserve(at, nxt, destination)
        self.last = grant
        if not grant.granted:
            self.held = None
            return None
        if grant.route:
            self.nav.follow(grant.route)
        self.held = (at, grant.next if nxt else "", destination)
        return grant
