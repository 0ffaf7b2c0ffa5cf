"""The action translator's rule (paper section 5.6): agent action literals -> robot commands.

`drive(D)` drives for a short while (`drive_time`) with the speeds for D, then stops unless another
drive came; `drive(forward)` keeps to the line meanwhile (drive(left|right)'s correction while the
line is off-centre), so that leaving a post straight on, where the agent drives forward blind while
the post's code is in view, does not carry a heading error from the crossing off the line. A `drive(stop)` that comes while a drive is still under way is ignored: the drive
completes its short distance first, as the paper's translator let actions complete. Without this,
the agent's `drive(forward)` to leave a post is cancelled by the `drive(stop)` its path-following
plan sends while the post's QR code is still in view, and the robot never leaves. `drive(spiral)` drives an Archimedean spiral about where the search began, widening with the time
spent searching (not with the number of calls: the agent asks several times a second), with
`spiral_pitch` between loops so that the sensor bar sweeps every strip of floor once, curving toward
the side the line was last
seen. `turn(D)` turns in place until the line sensor has seen the line leave the centre and come
back to it, after at least `turn_min_angle` (`turn(around)`, the U-turn: counter-clockwise and
`turn_around_min_angle`, past any branch on the left to the line behind; or `turn_timeout` passes), then drives on along the
line it found (following it, with
drive(left|right)'s corrections) for `turn_exit_time`
so that it has left the post when the turn is over (the paper's turn was repeated forward-creeping
drives, which left the post by themselves; turning in place does not, and a robot that finishes
its turn still on the post is told to turn again, as the navigator only knows where it came from);
meanwhile the motion actions the agent keeps sending
(drive/turn) are ignored (station(dock|undock) ends the turn), as the paper's translator did, and listed in the log when the turn
ends. `station(dock)` told with the robot turned off the tape's heading (a turn on the dock's post cut
short by the battery going low) turns back to it first (motion actions ignored meanwhile), as the Create
docks and later backs off the way it faces. A line lost within `recover_time` of being seen off to one
side (for `recover_min_off` at least) is looked for on that side: the drive(forward)s meanwhile curve that way (`recover_linear`,
`recover_angular`), unless a post's code is in view. An unknown or malformed action stops the robot: it is never left driving on a stale command.
Actions and perceptions are read with the agent's own parser (`jasonpy.wire`); a perception message
that is not a line of ground literals is refused as a whole (`on_perceptions` raises WireError).

The core is clock-driven and ROS-free: the node calls `on_action`, `on_perceptions` (or `on_line`)
and `tick(now)` and publishes the commands they return.

Action feedback (an action given with a `request` id, `take_answers`): every request is answered
once. A drive succeeds when its short distance is done (a drive(stop) at once, or when the drive
under way is); a turn when the line is centred and the post left, and times out on `turn_timeout`;
station(dock) when the Create reports charging (`on_charging`), and times out after
`station_timeout`; station(undock) when it no longer does; setDestination at once; an unknown or
malformed action fails at once. The agent waits for each answer, so a motion request that comes
during a turn or a drive comes from an intention that replaced the waiting one: it takes over, and
the request it replaces fails as superseded (without feedback, a turn still ignores them).
"""
from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from typing import Callable, Dict, List, Optional, Tuple, Union

from jasonpy.wire import Struct, WireError, atom_arg, parse_line, parse_literal


def line_states(text: str) -> List[str]:
    """X of each `line(X)` (X an atom) in a perception message; WireError if the message is malformed."""
    return _line_states(parse_line(text))


def _line_states(lits) -> List[str]:
    out = []
    for lit in lits:
        if lit.functor == "line" and len(lit.args) == 1 and not lit.neg:
            try:
                out.append(atom_arg(lit, 0))
            except WireError:
                continue   # line(3) is not a state this translator knows: as if absent
    return out


@dataclass(frozen=True)
class Velocity:
    linear: float   # m/s, +x forward
    angular: float  # rad/s, + counter-clockwise (left)


STOP = Velocity(0.0, 0.0)


@dataclass(frozen=True)
class Dock:
    pass


@dataclass(frozen=True)
class Undock:
    pass


@dataclass(frozen=True)
class SetDestination:
    post: str


Command = Union[Velocity, Dock, Undock, SetDestination]


@dataclass(frozen=True)
class Speeds:
    forward: float = 0.2          # drive(forward), m/s
    # drive(left|right): forward while correcting. Measured in lockstep trials (8 clean missions a
    # map): 0.1 m/s at 0.5 rad/s spent a quarter of the tunnels' time at half speed (time 1.23x the
    # bound); 0.15 at 0.35 corrects as surely (max cross-track 3 cm) at 1.12x; 0.2 at 0.35 overshoots
    # past 5 cm
    correct_linear: float = 0.15
    correct_angular: float = 0.35  # rad/s
    backward_linear: float = 0.1   # drive(backward): slowly, there are no sensors behind
    turn_angular: float = 0.6     # turn(left|right): in place, rad/s
    spiral_linear: float = 0.1
    spiral_angular: float = 1.0   # rad/s at the start of a search (radius spiral_linear/spiral_angular)
    spiral_pitch: float = 0.08    # m between successive loops (about the sensor bar's width)
    drive_time: float = 0.5       # s one drive action lasts (the paper's "short distance")
    turn_timeout: float = 8.0     # s before a turn that never finds the line gives up
    turn_exit_time: float = 0.75  # s driven forward along the found line to leave the post
    turn_min_angle: float = 0.6   # rad turned before the centred line counts as the new one
    turn_around_min_angle: float = 2.6   # turn(around): the line behind, not a branch on the side
    post_lead: float = 0.05       # m before the axle is over a post that the camera first reads its code
                                  # (the camera's view: 4.4-7 cm in trials; less than the mean, as a late
                                  # first read carries the turn past the post): a turn told then drives on
                                  # first. 40 clean missions a map: 5.5 cm left a corner 5.3 cm behind,
                                  # 4.5 cm stopped short of dead ends and lost their code
    post_clear_time: float = 0.35  # s a turn drives on after the post left view: the agent's latched
                                   # perception of it lags (0.25 s), and a post still perceived is turned at again
    post_reseen_m: float = 0.10   # m past a post within which its code back in view is the same arrival
    search_found_time: float = 0.3   # s the line must stay in view to end a spiral search
    # a line lost within recover_time of being seen off to one side went out that way (a bend sharper
    # than drive(left|right) follows): the drive(forward)s the agent creeps on with curve that way
    # instead of straight on, where the spiral search began 5 cm off (tunnels mission 43)
    recover_linear: float = 0.1
    recover_angular: float = 1.0   # rad/s (0.8 found the line past the sharp bend of tunnels' t33-t34 tape
                                   # a tick after the creeps were used up: a spiral search, mission 43)
    recover_time: float = 0.6      # s
    # ...if it was off to that side this long before it was lost: at a corner the side diode crosses
    # the tape across for one sample (0.1 s), then the line is lost before the post's code is in view,
    # and the curve cut the corner (analogue mission 70: stopped 2 cm off post2's centre)
    recover_min_off: float = 0.15  # s
    realign_tolerance: float = 0.05   # rad off the tape's heading that station(dock) turns back first
    station_timeout: float = 30.0  # s before a station(dock|undock) request the Create never confirms fails
    undock_backoff_time: float = 2.5   # s the Create backs off its dock after station(undock) (create_driver's
                                       # ~undock_distance / ~undock_speed), taking no cmd_vel meanwhile. A turn
                                       # told then (the U-turn at the dock's post, its code in view as the robot
                                       # began backing) waits for it, drives back along the line to the post and
                                       # turns there: 25 cm off, on bare tape, the agent saw the line lost
                                       # through the turn and ran its search plans (a spiral search each undock).
                                       # 0: none (robot.launch, whose driver turns the robot round itself)


Log = Callable[[str, str], None]  # (level: debug/info/warn/error, message)


def _no_log(level: str, message: str) -> None:
    pass


@dataclass(frozen=True)
class Answer:
    """The outcome of one action request (mailbot_agent/ActionStatus)."""
    request: int
    ok: bool
    reason: str = ""
    timed_out: bool = False


@dataclass
class _Turn:
    action: str
    velocity: Velocity
    started: float
    seen_off_centre: bool
    ignored: Counter
    exit_until: Optional[float] = None  # set once the line is centred: driving off the post
    request: Optional[int] = None
    min_angle: float = 0.6              # rad turned before a centred line ends the turn
    rate: float = 0.0                   # rad/s of the turn in place
    approach_until: Optional[float] = None   # driving on to the post's centre before turning
    hold_until: Optional[float] = None       # the Create still backing off its dock: not turning yet
    seek_post: bool = False                  # then driving back along the line until the post is in view


@dataclass
class _Realign:
    """Turning back onto the tape's heading before station(dock) docks: the Create docks (and later
    backs off) the way it faces, and a turn on the dock's post cut short by the battery going low left
    it tens of degrees off the tape (tunnels mission 81: the back-off went 16.7 cm off it)."""
    velocity: Velocity
    until: float
    ignored: Counter


@dataclass
class _Station:
    """A station request waiting for the Create's charging state."""
    request: int
    action: str
    want_charging: bool
    deadline: float


class Translator:
    def __init__(self, speeds: Speeds = Speeds(), log: Log = _no_log) -> None:
        self.speeds = speeds
        self.log = log
        self.line: Optional[str] = None        # last line(X) perceived
        self.last_side: str = "left"           # where the line was last seen off-centre
        self.search_started: Optional[float] = None   # when the current spiral search began
        self._search_side = 1.0                # the side it curves to, fixed for the whole search
        self._seen_since: Optional[float] = None   # since when the line is in view without a break
        self._drive: Optional[Velocity] = None
        self._along_line = False               # the drive under way is drive(forward): it keeps to the line
        self._drive_until = 0.0
        self._turn: Optional[_Turn] = None
        self.charging: Optional[bool] = None   # the Create's last word; None: not heard yet
        self.on_post = False   # whether the line sensor's last message came with a post point
        self.post_left_at = -math.inf   # when the post point last went out of view
        # metres driven forward as commanded (no encoders here), and the reading when the post in
        # view came into view while driving: how far short of the post's centre a turn is told
        self._odometer = 0.0
        self._odometer_at: Optional[float] = None
        self._linear = 0.0
        # the heading (rad, from where the translator started) as commanded, like the odometer, and
        # its value when the robot last drove along the line: the tape's heading where it stands
        self._angular = 0.0
        self._heading = 0.0
        self._tape_heading: Optional[float] = None
        self._realign: Optional[_Realign] = None
        self._off_side_since = -math.inf   # since when the line is seen off-centre on the side it is on
        self._lost_side: Optional[str] = None   # the side it was on just before it was lost (None: centred)
        self._lost_at = -math.inf
        self._post_seen_at_m: Optional[float] = None
        # (post, reading the approach to it is counted from) of the post last in view: the same code
        # back after dropping out of view for a frame or two is the same arrival, not a new one (a new
        # one restarted the lead: a turn told then was carried some 5 cm past the post, off a corner's
        # tape, or, told on the post where the robot had stopped, started beyond the code's view)
        self._sighting: Optional[Tuple[str, float]] = None
        self._arriving = True    # False from a station action until the post is out of view: backed
                                 # off the dock, the robot is on its post already
        self._answers: List[Answer] = []
        self._drive_requests: List[Tuple[int, str]] = []   # answered when the drive under way ends
        self._station: Optional[_Station] = None
        self._request: Optional[int] = None     # the request of the action being handled
        self._undock_until = -math.inf          # when the Create's back-off from its dock is over
        self._came_from: Optional[str] = None   # B of the postPoint(A,B) in view (unknown: put down there)
        self._post_name: Optional[str] = None   # A of it

    @property
    def turning(self) -> bool:
        return self._turn is not None

    def spiral_rate(self, searching: float) -> float:
        """Turn rate (rad/s, unsigned) `searching` seconds into a spiral search.

        On an Archimedean spiral r = r0 + b*theta driven at speed v, r dr = b v dt, so
        r(t) = sqrt(r0^2 + 2 b v t) and the turn rate is v / r(t); b = pitch / (2 pi).
        """
        s = self.speeds
        r0 = s.spiral_linear / s.spiral_angular
        b = s.spiral_pitch / (2.0 * math.pi)
        return s.spiral_linear / math.sqrt(r0 * r0 + 2.0 * b * s.spiral_linear * max(0.0, searching))

    # -- inputs -------------------------------------------------------------------------------
    def on_line(self, state: str, now: float) -> List[Command]:
        self._advance(now)
        return self._moved(self._on_line(state, now))

    def _on_line(self, state: str, now: float) -> List[Command]:
        if state == "lost" and self.line != "lost":
            self._lost_at = now
            self._lost_side = (self.line if self.line in ("left", "right")
                               and now - self._off_side_since >= self.speeds.recover_min_off else None)
        if state in ("left", "right") and state != self.line:
            self._off_side_since = now
        self.line = state
        if state in ("left", "right"):
            self.last_side = state
        # the line is found, and the next search starts tight again, once it stays in view: a
        # flickering diode that lights for a sample must not restart the spiral where the robot is
        # (the search walked off, a new tight spiral at each blip, into a tunnel's wall)
        if state == "lost":
            self._seen_since = None
        elif self._seen_since is None:
            self._seen_since = now
        if self._seen_since is not None and now - self._seen_since >= self.speeds.search_found_time:
            self.search_started = None
        turn = self._turn
        if turn is None:
            return self._keep_to_line(state, now)
        if turn.hold_until is not None:
            return []
        if turn.seek_post or turn.approach_until is not None or turn.exit_until is not None:
            return self._exit_along(turn, state)
        if state != "center":
            turn.seen_off_centre = True
            return []
        if not turn.seen_off_centre:
            return []  # still on the line it started from
        if (now - turn.started) * self.speeds.turn_angular < turn.min_angle:
            # a wobble at the start (a crossing tape, the robot a centimetre off the line) takes the
            # line off the centre diode and back well before the bar has swept to another line
            return []
        if self.speeds.turn_exit_time <= 0:
            return self._end_turn(now, "line centred")
        turn.exit_until = now + self.speeds.turn_exit_time
        turn.velocity = Velocity(self.speeds.forward, 0.0)
        return [turn.velocity]

    # -- the approach to a post: how far the robot drove since it came into view ---------------------
    def _advance(self, now: float) -> None:
        if self._odometer_at is not None and now > self._odometer_at:
            self._odometer += max(0.0, self._linear) * (now - self._odometer_at)
            self._heading += self._angular * (now - self._odometer_at)
        self._odometer_at = now
        if self._linear > 0 and self.line in ("center", "left", "right") and self.search_started is None:
            self._tape_heading = self._heading

    def _moved(self, commands: List[Command]) -> List[Command]:
        for c in commands:
            if isinstance(c, Velocity):
                self._linear, self._angular = c.linear, c.angular
                if c.linear <= 0.0:
                    # at rest (or turning) on the post: arrived; what comes next starts from here
                    self._post_seen_at_m = None
                    if self.on_post and self._post_name is not None:   # the lead is used up here
                        self._sighting = (self._post_name, self._odometer - self.speeds.post_lead)
        return commands

    def _approach_left(self) -> Optional[float]:
        """Metres still to drive before the axle is over the post in view; None when unknown (no
        post in view, or one the robot was already on)."""
        if not self.on_post or self._post_seen_at_m is None:
            return None
        return max(0.0, self.speeds.post_lead - (self._odometer - self._post_seen_at_m))

    def _along(self, state: Optional[str]) -> Optional[Velocity]:
        """Forward along the line: drive(left|right)'s correction while it is off-centre, else
        straight on (None: nothing to follow, across or lost)."""
        s = self.speeds
        return {"center": Velocity(s.forward, 0.0), "left": Velocity(s.correct_linear, s.correct_angular),
                "right": Velocity(s.correct_linear, -s.correct_angular)}.get(state)

    def _corrections(self) -> Tuple[Velocity, Velocity]:
        """drive(left|right)'s velocities."""
        return self._along("left"), self._along("right")

    def _recover(self, now: float) -> Optional[Velocity]:
        """Forward while the line is lost: curving back toward the side it went out on, if it was
        off-centre there (for recover_min_off) within recover_time (None: nothing known, straight on). Not with a post's
        code in view: the tape ends or turns at the post (a corner), whose centre is straight on."""
        if self.line != "lost" or self.on_post or self._lost_side is None \
                or now - self._lost_at > self.speeds.recover_time:
            return None
        left, right = self._recoveries()
        return left if self._lost_side == "left" else right

    def _recoveries(self) -> Tuple[Velocity, Velocity]:
        """The two curves _recover drives: back toward a line lost on the left, on the right."""
        s = self.speeds
        return Velocity(s.recover_linear, s.recover_angular), Velocity(s.recover_linear, -s.recover_angular)

    def _keep_to_line(self, state: str, now: float) -> List[Command]:
        if not self._along_line or self._drive is None or now >= self._drive_until:
            return []
        velocity = self._along(state) or self._recover(now)
        if velocity is None or velocity == self._drive:
            return []
        self._drive = velocity
        return [velocity]

    def _exit_along(self, turn: _Turn, state: str) -> List[Command]:
        """Leaving the post, the line is followed as drive(left|right|forward) would: the turn ends
        when the centre diode first meets the new line, and unless the robot stood exactly on the
        post that is some degrees short of the line's heading, which a straight exit turns into a
        drift off the line (then a search)."""
        velocity = self._along(state)
        if velocity is None or velocity == turn.velocity:
            return []   # across or lost: hold the last command, the exit is short
        turn.velocity = velocity
        return [velocity]

    def on_perceptions(self, text: str, now: float) -> List[Command]:
        """A `perceptions` message: each `line(X)` in it is `on_line(X)`; WireError for a malformed one."""
        lits = parse_line(text)
        states = _line_states(lits)
        out: List[Command] = []
        if states:   # the sensor node's message: a post point is in it while one is in view
            self._advance(now)
            posts = [lit for lit in lits if lit.functor == "postPoint" and not lit.neg]
            on_post = bool(posts)
            self._came_from = str(posts[0].args[1]) if posts and len(posts[0].args) == 2 else None
            post = str(posts[0].args[0]) if posts and posts[0].args else None
            if self.on_post and not on_post:
                self.post_left_at = now
                self._arriving = True
            if on_post and not self.on_post:   # seen while standing (put down on it): no approach
                self._post_seen_at_m = self._odometer if self._linear > 0 and self._arriving else None
                again = self._sighting
                if (self._post_seen_at_m is not None and again is not None and again[0] == post
                        and self._odometer - again[1] <= self.speeds.post_lead + self.speeds.post_reseen_m):
                    self._post_seen_at_m = again[1]
                if self._post_seen_at_m is not None:
                    self._sighting = (post, self._post_seen_at_m)
                elif again is not None and again[0] != post:
                    self._sighting = None
            self._post_name = post if on_post else None
            arrived = on_post and not self.on_post
            self.on_post = on_post
            if arrived and self._drive is not None and self._drive in self._recoveries():
                # the line lost at a corner (its tape went off to the side): on straight to its post,
                # as a curve carried on to the post's centre cut the corner
                self._drive = Velocity(self.speeds.forward, 0.0)
                out += self._moved([self._drive])
        for state in states:
            out += self.on_line(state, now)
        return out

    def on_charging(self, charging: bool, now: float) -> List[Command]:
        """The Create's charging state (create_driver's battery/charging_state)."""
        self.charging = charging
        st = self._station
        if st is not None and charging == st.want_charging:
            self._station = None
            self._answer(st.request, True)
        return []

    def take_answers(self) -> List[Answer]:
        """The requests answered since the last call, in order."""
        out, self._answers = self._answers, []
        return out

    def on_action(self, text: str, now: float, request: Optional[int] = None) -> List[Command]:
        """One action; with a `request` id it is answered (`take_answers`), now or when it ends."""
        self._request = request
        self._advance(now)
        try:
            return self._moved(self._action(text, now))
        finally:
            self._request = None

    def _action(self, text: str, now: float) -> List[Command]:
        try:
            lit = parse_literal(text)
        except WireError as exc:
            return self._refuse(f"malformed action: {exc}")
        handler = {"drive": self._drive_action, "turn": self._turn_action,
                   "station": self._station_action, "setDestination": self._destination_action}.get(lit.functor)
        if handler is None or len(lit.args) != 1:
            return self._refuse(f"unknown action '{lit}' (expected drive/1, turn/1, station/1, setDestination/1)")
        # station(dock|undock) ends a turn: ignored, the agent would believe itself docked and wait
        # on the dock for a charge that never comes
        if self._turn is not None and lit.functor not in ("setDestination", "station"):
            if self._request is None and lit.functor == "turn" and self._rethink(lit, now):
                return [self._turn.velocity]
            if self._request is None:
                self._turn.ignored[str(lit)] += 1
                self.log("debug", f"ignored {lit} during {self._turn.action}")
                return []
            self._supersede(str(lit))
        if self._realign is not None and lit.functor in ("drive", "turn"):
            if self._request is None:    # the agent's path-following plans, waiting for the dock
                self._realign.ignored[str(lit)] += 1
                return []
            self._supersede(str(lit))    # an intention that took over: the dock is off
            self._end_realign(f"{lit} came")
        try:
            return handler(lit, now)
        except WireError as exc:
            return self._refuse(f"malformed action: {exc}")

    def tick(self, now: float) -> List[Command]:
        """What to send now: the active motion repeated, or the stop that ends it."""
        self._advance(now)
        return self._moved(self._tick(now))

    def _tick(self, now: float) -> List[Command]:
        st = self._station
        if st is not None and now >= st.deadline:
            self._station = None
            state = "charging" if st.want_charging else "not charging"
            self._answer(st.request, False, f"{st.action}: the Create did not report {state} within "
                                            f"{self.speeds.station_timeout:g} s", timed_out=True)
        if self._realign is not None:
            if now < self._realign.until:
                return [self._realign.velocity]
            self._end_realign("on the tape's heading")
            return [STOP, Dock()]
        if self._turn is not None:
            turn = self._turn
            if turn.hold_until is not None:
                if now < turn.hold_until:
                    return []      # the driver's back-off owns the wheels
                turn.hold_until, turn.started, turn.seek_post = None, now, True
                turn.velocity = self._along(self.line) or Velocity(self.speeds.forward, 0.0)
            if turn.seek_post:
                if self.on_post:    # the code in view again: on to the post's centre, as arriving
                    turn.seek_post = False
                    turn.approach_until = now + self.speeds.post_lead / self.speeds.forward
                elif now - turn.started > self.speeds.turn_timeout:
                    return self._end_turn(now, f"the post did not come back into view within "
                                               f"{self.speeds.turn_timeout:.1f} s of backing off the dock",
                                          level="warn", ok=False)
                return [turn.velocity]
            if turn.approach_until is not None:
                if now < turn.approach_until:
                    return [turn.velocity]
                turn.approach_until, turn.started = None, now     # on the post: the turn begins
                turn.seen_off_centre = self.line not in (None, "center")
                turn.velocity = Velocity(0.0, turn.rate)
                return [turn.velocity]
            if self._turn.exit_until is not None:
                # the turn ends (its request is answered) only once the sensor no longer sees the
                # post: an agent that still perceives the post is told to turn again, and turns off
                # the line it just found
                leaving = self.on_post or now - self.post_left_at < self.speeds.post_clear_time
                if now < self._turn.exit_until or (leaving and now - self._turn.started <= self.speeds.turn_timeout):
                    return [self._turn.velocity]
                if leaving:
                    return self._end_turn(now, f"timed out after {self.speeds.turn_timeout:.1f} s still on the post",
                                          level="warn", ok=False)
                return self._end_turn(now, "line centred and the post left behind")
            if now - self._turn.started > self.speeds.turn_timeout:
                return self._end_turn(now, f"timed out after {self.speeds.turn_timeout:.1f} s without "
                                           "finding the line centred", level="warn", ok=False)
            return [self._turn.velocity]
        if self._drive is not None:
            if now < self._drive_until:
                return [self._drive]
            self._drive = None
            self._drives_done()
            return [STOP]
        return []

    # -- actions ------------------------------------------------------------------------------
    def _drive_action(self, lit: Struct, now: float) -> List[Command]:
        how = atom_arg(lit, 0)
        s = self.speeds
        if how == "stop":
            left = self._approach_left()
            if self._drive is not None and left is not None:
                # arriving: the drive under way ends over the post, not a short distance past it
                # (at a tape's end the bar and the camera would lose the line and the code)
                self._drive_until = min(self._drive_until, now + left / s.forward)
                # ...keeping to the line: a correction under way went on to the side the line had
                # left (tunnels t25: stopped 16 degrees off the tape, the line lost, a spiral search)
                self._along_line = self._along_line or self._drive in self._corrections()
            if self._drive is not None and now < self._drive_until:
                self.log("debug", f"ignored {lit}: the current drive completes first "
                                  f"({self._drive_until - now:.2f} s left)")
                if self._request is not None:   # done when that drive is
                    self._drive_requests.append((self._request, str(lit)))
                return []
            self._drive = None
            self._drives_done()
            self._answer(self._request, True)
            return [STOP]
        self._along_line = how == "forward"
        if how == "spiral":
            if self.search_started is None:
                self.search_started = now
                self._search_side = 1.0 if self.last_side == "left" else -1.0
            velocity = Velocity(s.spiral_linear, self._search_side * self.spiral_rate(now - self.search_started))
        elif how == "forward":
            velocity = self._along(self.line) or self._recover(now) or Velocity(s.forward, 0.0)
        elif how in ("left", "right"):
            velocity = self._along(how)      # the correction drive(forward) makes of an off-centre line
        elif how == "backward":              # away from a cliff or an obstacle: slowly, no sensors behind
            velocity = Velocity(-s.backward_linear, 0.0)
        else:
            raise WireError(f"{lit}: drive direction must be forward, backward, left, right, stop or spiral")
        for n, action in self._drive_requests:
            self._answer(n, False, f"{action} superseded by {lit}")
        self._drive_requests = [] if self._request is None else [(self._request, str(lit))]
        self._drive, self._drive_until = velocity, now + s.drive_time
        return [velocity]

    def _turn_action(self, lit: Struct, now: float) -> List[Command]:
        how = atom_arg(lit, 0)
        if how not in ("left", "right", "around"):
            raise WireError(f"{lit}: turn direction must be left, right or around")
        rate, min_angle = self._turn_motion(how)
        self._drive = None
        self._supersede(str(lit))
        self.search_started = None
        self._turn = turn = _Turn(str(lit), Velocity(0.0, rate), now,
                                  seen_off_centre=self.line not in (None, "center"), ignored=Counter(),
                                  request=self._request, min_angle=min_angle, rate=rate)
        lead = self._approach_left() or 0.0
        if now < self._undock_until:
            turn.hold_until = self._undock_until
        elif lead > 0:
            # told as the code came into view, short of the post: turning there would meet the new
            # tape off its start (a heading error, a detour) or sweep past a branch
            turn.approach_until = now + lead / self.speeds.forward
            turn.velocity = self._along(self.line) or Velocity(self.speeds.forward, 0.0)
        return [] if turn.hold_until is not None else [turn.velocity]

    def _turn_motion(self, how: str) -> Tuple[float, float]:
        """(rad/s, rad turned before a centred line ends it) of turn(how)."""
        s = self.speeds
        rate = -s.turn_angular if how == "right" else s.turn_angular
        # around (the navigator's behind) sweeps past the branches on its left to the line behind
        return rate, s.turn_around_min_angle if how == "around" else s.turn_min_angle

    def _rethink(self, lit: Struct, now: float) -> bool:
        """Another turn told while one turns in place on the post: the agent changed its mind there
        (a battery gone low, a new destination), as the same turn told again does not. It turns the
        new way, as if told on arrival: the angle turned so far counts, the same way round it goes on,
        the other way it must come back past where it started first. Once the new line is found
        (driving off the post) it is too late: the turn ends and the agent turns at the next post.
        Not on the first post seen (postPoint(P,unknown)): there the navigator reads the robot's
        heading from the code as it turns, and its answer changes with it."""
        turn = self._turn
        how = atom_arg(lit, 0)
        if (str(lit) == turn.action or self._came_from in (None, "unknown") or how not in ("left", "right", "around") or turn.hold_until is not None
                or turn.seek_post or turn.approach_until is not None or turn.exit_until is not None):
            return False
        rate, min_angle = self._turn_motion(how)
        turned = (now - turn.started) * abs(turn.rate)
        self.log("info", f"{turn.action} turned {turned:.2f} rad when {lit} came: turning {how} instead")
        turn.action, turn.ignored = str(lit), Counter()
        if (rate > 0) == (turn.rate > 0):
            turn.min_angle = min_angle                # from where it started, as told then
        else:
            turn.started, turn.rate, turn.min_angle = now, rate, min_angle + turned
            turn.seen_off_centre = self.line not in (None, "center")
            turn.velocity = Velocity(0.0, rate)
        return True

    def _station_action(self, lit: Struct, now: float) -> List[Command]:
        how = atom_arg(lit, 0)
        if how not in ("dock", "undock"):
            raise WireError(f"{lit}: station takes dock or undock")
        self._drive = None
        self._supersede(str(lit))
        self._arriving, self._post_seen_at_m = False, None
        if self._turn is not None:
            self._end_turn(now, f"{lit} came")
        realigning = self._realign is not None
        if realigning and how == "undock":
            self._end_realign(f"{lit} came")
        if self._request is not None:
            self._station = _Station(self._request, str(lit), how == "dock", now + self.speeds.station_timeout)
            self.on_charging(bool(self.charging), now)   # already there: answered at once
        if how == "dock":
            self._undock_until = -math.inf
            if realigning:
                return []          # told again while turning back: docks when on the tape's heading
            off = self._off_tape()
            if abs(off) > self.speeds.realign_tolerance:
                rate = math.copysign(self.speeds.turn_angular, -off)
                self._realign = _Realign(Velocity(0.0, rate), now + abs(off) / self.speeds.turn_angular, Counter())
                self.log("info", f"{lit}: turning {math.degrees(-off):+.0f} deg back to the tape's heading first")
                return [self._realign.velocity]
            return [STOP, Dock()]  # the Create's own docking behaviour must not fight a cmd_vel
        self._undock_until = now + self.speeds.undock_backoff_time
        return [Undock()]

    def _destination_action(self, lit: Struct, now: float) -> List[Command]:
        post = atom_arg(lit, 0)
        self._answer(self._request, True)
        return [SetDestination(post)]

    # -- answers ------------------------------------------------------------------------------
    def _answer(self, request: Optional[int], ok: bool, reason: str = "", timed_out: bool = False) -> None:
        if request is not None:
            self._answers.append(Answer(request, ok, reason, timed_out))

    def _drives_done(self) -> None:
        for n, _ in self._drive_requests:
            self._answer(n, True)
        self._drive_requests = []

    def _supersede(self, by: str) -> None:
        """A new motion took over: whatever request the old one answered fails, naming it."""
        for n, action in self._drive_requests:
            self._answer(n, False, f"{action} superseded by {by}")
        self._drive_requests = []
        if self._turn is not None and self._turn.request is not None:
            self.log("info", f"{self._turn.action} superseded by {by}")
            self._answer(self._turn.request, False, f"{self._turn.action} superseded by {by}")
            self._turn = None
        if self._station is not None:
            self._answer(self._station.request, False, f"{self._station.action} superseded by {by}")
            self._station = None

    def _off_tape(self) -> float:
        """Rad the robot's heading is to the left of the tape's (0 when unknown: never driven along it)."""
        if self._tape_heading is None:
            return 0.0
        return math.remainder(self._heading - self._tape_heading, 2.0 * math.pi)

    # -- endings ------------------------------------------------------------------------------
    def _end_realign(self, why: str) -> None:
        self.log("info", f"turn back to the tape's heading ended: {why}; ignored meanwhile: "
                         f"{_counted(self._realign.ignored)}")
        self._realign = None

    def _end_turn(self, now: float, why: str, level: str = "info", ok: bool = True) -> List[Command]:
        turn = self._turn
        self._turn = None
        self.log(level, f"{turn.action} ended after {now - turn.started:.2f} s: {why}; ignored meanwhile: "
                        f"{_counted(turn.ignored)}")
        self._answer(turn.request, ok, "" if ok else f"{turn.action} {why}", timed_out=not ok)
        return [STOP]

    def _refuse(self, why: str) -> List[Command]:
        if self._turn is not None:
            why += f" (aborting {self._turn.action})"
        self._supersede("a refused action")
        self._turn = None
        self._drive = None
        self._realign = None
        self._answer(self._request, False, why)
        self.log("error", f"{why}; stopping the robot")
        return [STOP]


def _counted(ignored: Dict[str, int]) -> str:
    """`drive(forward) x3, turn(left) x1`, or `nothing`: what a turn or turn back left undone."""
    return ", ".join(f"{a} x{n}" for a, n in sorted(ignored.items())) or "nothing"
