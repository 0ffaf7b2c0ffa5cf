"""The traffic manager's core: single-lane tapes, so posts and edges are reserved one robot at a time.

A robot holds the post it stands on and, before leaving it, asks for the next edge and the post at its
end (`reserve(robot, at, next, destination)`); arriving at another post releases everything else it
held. A request that finds the edge or the post held by another robot waits, and is granted as soon
as they are released (in the order the requests came), so the robot's next question finds it granted.

Waiting robots form a wait-for graph (robot -> the robots holding what it asked for). A cycle in it
is a deadlock (two robots facing each other on one tape, three round a loop): the robot whose request
closes the cycle is moved out of it, by a route to its destination that avoids the post it waits for
(the navigator's own A*, `plan_route(avoid=...)`), or else by backing off to a free neighbouring
post. When it can do neither, it waits and another robot of the cycle is moved when it asks again.

A robot that turns at a post may sweep past the tape it was told to take and leave on the next one
(fleet bench: told turn(right) at t24 and at t14, a robot left back on the tape it came by, into the
robot following it). On a grid that next tape (`overshoot`) is the one it came by for every quarter
turn, so a robot whose turn overshoots onto it keeps that tape and the post behind, which it held
on the way, until it reports its next post: the robot behind waits one post further back. Turns
and waits also end on other tapes (granted t24 -> t14, a robot reported t23), so a robot leaving a
post holds the free posts beside it too until it reports the next one (it never waits for them). A
robot that still reports a post it was not granted is counted (`strays`). Two waiting robots that
each keep what the other needs give it up (`yields`), and a robot waiting for a gridlock (a cycle
none of whose robots can move) steps aside to make room for it.

A robot parked on a post (it delivered there, or stands on its dock) asks for nothing, so it is in no
cycle, yet it may stay for good. A robot waiting for that post is sent round it when it can be;
when it cannot (the post leads to a dead end, as a mailroom off a corridor), the manager asks the
parked robot to give way: `take_give_ways()` hands out (robot, post to go to, for whom), the nearest
free post off the waiter's way, and the dispatcher sends it there if it is idle. When the parked
robot's only way out passes the waiter's own post (a robot delivered into the mailroom, a dead end off
t00, and the robot coming to collect there waits on t00), the waiter steps back first, to a free
post off that way out; the way out is held for the parked robot, so the waiter goes back in only
once the parked robot has come out of it, and the parked robot is asked to give way to a post off
both the waiter's ways (`_step_back`).

Nothing here knows ROS: the `traffic_manager` node is a shell around `TrafficManager`.
"""
from __future__ import annotations

import heapq
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Dict, FrozenSet, List, Optional, Set, Tuple

from mailbot_perception.maps import Map
from mailbot_perception.navigation import UnknownPost, plan_route, sweep_order, turn_direction, turn_that_reaches

Resource = Tuple[str, ...]   # ("post", NAME) or ("edge", A, B) with A < B


class TrafficError(ValueError):
    """A request the manager cannot take (a post off the map, posts with no edge between them)."""


def post_resource(name: str) -> Resource:
    return ("post", name)


def edge_resource(a: str, b: str) -> Resource:
    return ("edge",) + tuple(sorted((a, b)))


def describe(resource: Resource) -> str:
    return resource[1] if resource[0] == "post" else f"edge {resource[1]}-{resource[2]}"


def overshoot(map_: Map, previous: str, current: str, target: str) -> Optional[str]:
    """The tape (its far post) a turn at `current` toward `target`, arriving from `previous`, meets
    next when it sweeps past target's: where the robot leaves when the turn overshoots. None for a
    move straight on (no turn) or at a post of one tape."""
    if map_.edge(previous, current) is None or len(map_.neighbours(current)) < 2:
        return None
    said = turn_direction(map_, previous, current, target)
    if said == "forward":
        return None
    # the navigator's left or right; its behind is turn(left) unless only turn(right) reaches (the gate)
    turn = said if said in ("left", "right") else (turn_that_reaches(map_, previous, current, target) or "left")
    order = [n for _, n in sweep_order(map_, previous, current, turn)]
    after = order[(order.index(target) + 1) % len(order)]
    return None if after == target else after


@dataclass(frozen=True)
class Answer:
    """What a robot at `at` may do. granted: go to `next` (on `route` when the manager chose it:
    a reroute or a back-off); not granted: stop at `at` and ask again."""
    granted: bool
    next: str = ""
    route: Tuple[str, ...] = ()
    reason: str = ""
    step_back: bool = False     # granted as a step back, off a parked robot's only way out
    deadlock: bool = False      # the answer of a deadlock's breaking (or of its standing unbroken)

    @property
    def rerouted(self) -> bool:
        return bool(self.route)


@dataclass
class _Pending:
    at: str
    next: str
    destination: str
    needs: Tuple[Resource, ...]


@dataclass(frozen=True)
class GiveWay:
    """Robot `robot`, parked on the way of `waiter`, is asked to move to `to` (a free post off that way)."""
    robot: str
    to: str
    waiter: str
    reason: str


@dataclass(frozen=True)
class _StepBack:
    """Waiter `robot`-side record of a step back: it left `at` for `back` so that `parked`, standing on
    `parked_on`, can come out by `at` to `to`; `reserved` is that way out, held for the parked robot."""
    parked: str
    parked_on: str
    at: str
    back: str
    to: str
    reserved: FrozenSet[Resource]


@dataclass
class Counts:
    granted: int = 0
    waits: int = 0
    deadlocks: int = 0          # distinct cycles seen
    reroutes: int = 0
    backoffs: int = 0
    unbroken: int = 0           # answers to a robot in a cycle it could not leave (another one must)
    give_ways: int = 0          # parked robots asked to move off a waiting robot's way
    strays: int = 0             # a robot reported a post it held no grant for (a turn that overshot)
    yields: int = 0             # deadlocks broken by a waiting robot giving up the tape behind it
    unasked: int = 0            # a robot reported a post it moved to holding no grant at all (never asked)
    to_and_fro: int = 0         # a robot moved out of a deadlock let back onto the post it left for the
                                # robots it made way for before they passed (once per deadlock broken)
    step_backs: int = 0         # a waiter stepped back to let a parked robot out by the waiter's own post


@dataclass
class TrafficManager:
    map: Map
    holders: Dict[Resource, Set[str]] = field(default_factory=lambda: defaultdict(set))
    held: Dict[str, Set[Resource]] = field(default_factory=lambda: defaultdict(set))
    position: Dict[str, str] = field(default_factory=dict)
    came_from: Dict[str, str] = field(default_factory=dict)            # robot -> the post before `position`
    grant: Dict[str, Tuple[str, str]] = field(default_factory=dict)     # robot -> (at, next) it may take
    pending: Dict[str, _Pending] = field(default_factory=dict)          # insertion order: who asked first
    counts: Counts = field(default_factory=Counts)
    _cycles: Set[FrozenSet[str]] = field(default_factory=set)
    _stuck: Set[FrozenSet[str]] = field(default_factory=set)    # cycles none of whose robots could move
    asked_to_give_way: Dict[str, GiveWay] = field(default_factory=dict)   # parked robot -> the ask standing
    # a robot waiting to turn keeps the tape behind it (`overshoot`), but gives it up in a deadlock
    kept_behind: Dict[str, Set[Resource]] = field(default_factory=dict)
    _new_give_ways: List[GiveWay] = field(default_factory=list)
    # robot -> (the post it left, {robot it made way for: the post that one stood on}) of the last
    # deadlock it was moved out of, until each of those has passed (reported another post)
    _going_back_for: Dict[str, Tuple[str, Dict[str, str]]] = field(default_factory=dict)
    _to_and_fro_counted: Set[str] = field(default_factory=set)   # robots whose going back was counted
    _stepped_back: Dict[str, _StepBack] = field(default_factory=dict)   # waiter -> its step back standing

    # ---- the two requests
    def reserve(self, robot: str, at: str, next: str = "", destination: str = "") -> Answer:
        """Robot `robot` stands at `at` and wants to go to `next` ("": it stays, e.g. arrived)."""
        self._check(robot, at, next, destination)
        sb = self._stepped_back.get(robot)
        if sb is not None and not (at == sb.at or (at == sb.back and next == sb.at)):
            self._lapse(robot)      # it went elsewhere, or plans another way from where it waits
        behind = self._arrive(robot, at)
        # the tape it came by stays its own while it turns here (`overshoot`); the rest of what it held
        # on the way goes to the robots waiting for it first (one may be waiting for its next post)
        keep = behind & set(self._behind_needs(robot, at, next)) if next else set()
        self.held[robot] |= keep
        self._free(robot, behind - keep)
        answer = self._reserve(robot, at, next, destination)
        if keep and robot in self.pending:
            self.kept_behind[robot] = keep
        elif keep and robot not in self.grant:
            self._free(robot, keep)
        if sb is not None and self.grant.get(robot) == (sb.back, sb.at):
            self._stepped_back.pop(robot, None)    # the parked robot is out of its way out: back in
        return answer

    def _reserve(self, robot: str, at: str, next: str, destination: str) -> Answer:
        old = self.grant.get(robot)
        if old is not None and old != (at, next):
            self._drop_grant(robot)       # a new plan at the same post: the robot never left on the old one
        if not next:
            self.pending.pop(robot, None)
            return Answer(True, reason=f"{robot} holds {at}")
        if self.grant.get(robot) == (at, next):
            return Answer(True, next, reason=f"{robot} may go {at} -> {next}")
        needs = self._needs(robot, at, next)
        blockers = self._blockers(robot, needs) | self._withheld(robot, next)
        if not blockers:
            self._take(robot, at, next, needs)
            return Answer(True, next, reason=f"{robot} may go {at} -> {next}")
        same = self.pending.get(robot)
        if same is not None and (same.at, same.next) == (at, next):
            same.destination = destination      # asking again keeps its place in the queue
        else:
            self.pending.pop(robot, None)
            self.pending[robot] = _Pending(at, next, destination, needs)
        cycle = self._cycle_through(robot)
        parked = self._round_parked(robot, self.pending[robot], blockers) if cycle is None else None
        if parked is not None:
            return parked
        if cycle is None:
            room = self._make_room(robot, self.pending[robot], blockers)
            if room is not None:
                return room
            step = self._step_back(robot, self.pending[robot], blockers)
            if step is not None:
                return step
            self.counts.waits += 1
            return Answer(False, reason=self._held_by(robot, needs, self._withheld(robot, next))
                          + self._ask_parked(robot, self.pending[robot], blockers))
        return self._break(robot, cycle)

    def _make_room(self, robot: str, p: _Pending, blockers: Set[str]) -> Optional[Answer]:
        """A robot waiting for one of a deadlock's robots that could not leave the cycle (every post
        they could step to taken or on the others' ways: gridlock) steps aside itself, to a free post
        off their ways: the post it leaves is one they may step to. Robots round a T junction on the
        tunnels map stood so for good (test_traffic's drive, 6 robots)."""
        members = {m for c in self._stuck if c & blockers for m in c}
        if not members or robot in members:
            return None
        ways = {n for m in members if m in self.pending for n in self._way(self.pending[m])}
        back = self._no_way_back(robot, p.at)
        free = [n for n in self.map.neighbours(p.at) if n != p.next and n not in ways and n not in back
                and not self._blockers(robot, (edge_resource(p.at, n), post_resource(n)))]
        if not free:
            return None
        best = min(free, key=lambda n: (self.map.edge(p.at, n).cost, n))
        self._take(robot, p.at, best, self._way_out(robot, p.at, best))
        self.counts.backoffs += 1
        return Answer(True, best, (p.at, best), f"{robot} back off {p.at} -> {best}: room for the deadlock of "
                                                  f"{', '.join(sorted(members))}")

    def _not_back(self, robot: str) -> Set[str]:
        """{the post `robot` left when it was last moved out of a deadlock} while the robots it made way
        for have not passed: a way out of another deadlock does not take it back there. Moved round
        one robot to a deadlock with another on the other side, a robot was sent back round that
        one, into the first again, each break undoing the other: to and fro between t26 and t36 for
        1500 s, 15/30 delivered (fleet bench seed 4, first idle; it kept t26 behind it for its turn
        at t36, so the robot it had made way for could not take it meanwhile)."""
        gone = self._going_back_for.get(robot)
        return {gone[0]} if gone is not None else set()

    def _withheld(self, robot: str, nxt: str) -> Set[str]:
        """The robots `robot` made way for when it was last moved out of a deadlock, still waiting or on
        their way (not passed, not parked), when its next post `nxt` is the post it left for them: it
        waits for them as for a holder (not when that post is only the tape behind it, kept for a turn
        on its way out: test_a_deadlock_on_a_ring_is_broken_by_a_route_the_other_way_round).
        `_not_back` kept only the manager's own ways out off that post; the robot's own way on, asked
        from where it had backed off to, was granted as soon as the post was free. Fleet bench seed 0,
        least cost, from 1410 s to the sim timeout (5244 s): mailbot2 on t12, for t13 and (its turn
        there may overshoot) t02 behind it, waited for mailbot3 (backed off t02 -> t03 and straight
        back) and mailbot1 (t13 -> t14 and back), each back on its post before the other had left its
        own: 243 deadlocks, 238 to and fro, 13/30 delivered."""
        gone = self._going_back_for.get(robot)
        if gone is None or gone[0] != nxt:
            return set()
        return {w for w in gone[1] if w != robot and (w in self.pending or w in self.grant)}

    def _passed(self, robot: str, at: str) -> None:
        """`robot` reports `at`: it has passed for every robot that made way for it from elsewhere."""
        for other, (left, waiting) in list(self._going_back_for.items()):
            if robot in waiting and waiting[robot] != at:
                del waiting[robot]
                if not waiting:
                    del self._going_back_for[other]

    def release(self, robot: str) -> None:
        """Everything `robot` holds or waits for (it left the tapes, or its navigator stopped)."""
        if robot in self._stepped_back:
            self._lapse(robot)
        for waiter, sb in list(self._stepped_back.items()):
            if sb.parked == robot:
                del self._stepped_back[waiter]
        self._going_back_for.pop(robot, None)
        self._passed(robot, "")
        self.pending.pop(robot, None)
        self.grant.pop(robot, None)
        self.position.pop(robot, None)
        self.came_from.pop(robot, None)
        self.asked_to_give_way.pop(robot, None)
        self.kept_behind.pop(robot, None)
        self._free(robot, set(self.held.pop(robot, set())))

    # ---- what it knows
    def holding(self, robot: str) -> Set[Resource]:
        return set(self.held.get(robot, set()))

    def waits_for(self, robot: str) -> Set[str]:
        p = self.pending.get(robot)
        return self._blockers(robot, p.needs) | self._withheld(robot, p.next) if p else set()

    def take_give_ways(self) -> List[GiveWay]:
        """The asks to give way made since the last call (each once; `asked_to_give_way` keeps those
        standing until the robot moves)."""
        out, self._new_give_ways = self._new_give_ways, []
        return out

    def standing_give_ways(self) -> List[GiveWay]:
        """The asks whose robot has not moved yet while its waiter still waits for it (the node says
        them again now and then: a dispatcher that missed one, or started later, hears it)."""
        for robot, ask in list(self.asked_to_give_way.items()):
            sb = self._stepped_back.get(ask.waiter)
            stepping_back = sb is not None and sb.parked == robot
            if robot not in self.waits_for(ask.waiter) and not stepping_back:
                del self.asked_to_give_way[robot]    # the waiter went round, left, or was granted
        return list(self.asked_to_give_way.values())

    # ---- inside
    def _check(self, robot: str, at: str, next: str, destination: str) -> None:
        if not robot:
            raise TrafficError("no robot name")
        for what, name in (("post", at), ("next post", next), ("destination", destination)):
            if (name or what == "post") and name not in self.map.posts:
                raise TrafficError(f"{robot}: {what} '{name}' is not a post of map '{self.map.name}'")
        if next and self.map.edge(at, next) is None:
            raise TrafficError(f"{robot}: no edge {at}-{next} on map '{self.map.name}'")

    def _arrive(self, robot: str, at: str) -> Set[Resource]:
        """Its position is `at`; what it held besides is returned, for the caller to free (no longer
        counted as its own, though other robots still find it held until then)."""
        if self.position.get(robot) == at:
            return set()
        before = self.position.get(robot)
        granted = self.grant.get(robot)
        if granted is not None and granted[1] != at:
            self.counts.strays += 1
        elif granted is None and before is not None:
            self.counts.unasked += 1
        if before is not None and self.map.edge(before, at) is not None:
            self.came_from[robot] = before
        else:
            self.came_from.pop(robot, None)
        self.position[robot] = at
        self._passed(robot, at)
        self.asked_to_give_way.pop(robot, None)
        self.kept_behind.pop(robot, None)
        self.pending.pop(robot, None)
        self.grant.pop(robot, None)
        # standing there, it holds the post even if someone else reserved it: the other waits (no contact)
        here = post_resource(at)
        left = self.held[robot] - {here}
        self.held[robot] = {here}
        self.holders[here].add(robot)
        return left

    def _drop_grant(self, robot: str) -> None:
        at, _ = self.grant.pop(robot)
        self._free(robot, self.held[robot] - {post_resource(at)})

    def _needs(self, robot: str, at: str, nxt: str) -> Tuple[Resource, ...]:
        """The edge to `nxt` and that post, and the tape behind when a turn there may overshoot onto it."""
        return (edge_resource(at, nxt), post_resource(nxt)) + self._behind_needs(robot, at, nxt)

    def _way_out(self, robot: str, at: str, nxt: str) -> Tuple[Resource, ...]:
        """What a move the manager chose to break a deadlock or go round a parked robot takes: the
        tape behind only when no other robot holds it. Backing off or going round is usually a turn
        away from the robot it faces, and waiting for that one to leave the tape behind would leave
        the cycle standing (test_traffic's tunnels drive: gridlocks round t12)."""
        behind = tuple(r for r in self._behind_needs(robot, at, nxt) if not self._blockers(robot, (r,)))
        return (edge_resource(at, nxt), post_resource(nxt)) + behind

    def _beside(self, robot: str, at: str, nxt: str) -> Tuple[Resource, ...]:
        """The other posts next to `at` that no other robot holds: a robot leaving `at` holds them too
        until it reports its next post, so that none is let onto one meanwhile. It may leave on
        another tape than the one granted (fleet bench seed 2: granted t24 -> t14, it reported t23,
        where another robot had just been let in); it never waits for them."""
        return tuple(post_resource(n) for n in self.map.neighbours(at)
                     if n != nxt and not self._blockers(robot, (post_resource(n),)))

    def _behind_needs(self, robot: str, at: str, nxt: str) -> Tuple[Resource, ...]:
        back = self.came_from.get(robot)
        if back is None or back == nxt or overshoot(self.map, back, at, nxt) != back:
            return ()
        return (edge_resource(at, back), post_resource(back))

    def _take(self, robot: str, at: str, next: str, needs: Tuple[Resource, ...]) -> None:
        for r in needs + self._beside(robot, at, next):
            self.holders[r].add(robot)
            self.held[robot].add(r)
        self.grant[robot] = (at, next)
        self.pending.pop(robot, None)
        self.kept_behind.pop(robot, None)     # on its way: the turn needs it now
        if next in self._not_back(robot) and robot not in self._to_and_fro_counted:
            self._to_and_fro_counted.add(robot)
            self.counts.to_and_fro += 1
        self.counts.granted += 1

    def _free(self, robot: str, resources: Set[Resource]) -> None:
        for r in resources:
            self.holders[r].discard(robot)
            self.held[robot].discard(r)
            if not self.holders[r]:
                del self.holders[r]
        if resources:
            self._grant_waiting()

    def _grant_waiting(self) -> None:
        """Hand what was freed to the robots waiting for it, first asked first served."""
        for robot, p in list(self.pending.items()):
            if robot in self.pending and not self._blockers(robot, p.needs) and not self._withheld(robot, p.next):
                self._take(robot, p.at, p.next, p.needs)
        self._cycles = {c for c in self._cycles if all(r in self.pending for r in c)}
        self._stuck = {c for c in self._stuck if all(r in self.pending for r in c)}

    def _blockers(self, robot: str, needs) -> Set[str]:
        return {other for r in needs for other in self.holders.get(r, ()) if other != robot}

    def _held_by(self, robot: str, needs, withheld: Set[str] = frozenset()) -> str:
        parts = [f"{describe(r)} is held by {', '.join(sorted(self.holders[r] - {robot}))}"
                 for r in needs if self.holders.get(r, set()) - {robot}]
        if withheld:   # _withheld: the post it left is kept for the robots it made way for
            parts.append(f"{self._going_back_for[robot][0]} is kept for {', '.join(sorted(withheld))}, made way for")
        return f"{robot} waits: " + "; ".join(parts)

    def standing_deadlocks(self) -> Set[FrozenSet[str]]:
        """The distinct wait-for cycles among the robots waiting now (each as the set of its robots)."""
        return {frozenset(c) for r in list(self.pending) if (c := self._cycle_through(r)) is not None}

    def _cycle_through(self, robot: str) -> Optional[List[str]]:
        """The robots of a wait-for cycle that starts and ends at `robot`, or None (depth first)."""
        path: List[str] = [robot]
        seen = {robot}

        def visit(r: str) -> bool:
            for other in sorted(self.waits_for(r)):
                if other == robot:
                    return True
                if other not in seen:
                    seen.add(other)
                    path.append(other)
                    if visit(other):
                        return True
                    path.pop()
            return False

        return path if visit(robot) else None

    def _break(self, robot: str, cycle: List[str]) -> Answer:
        key = frozenset(cycle)
        if key not in self._cycles:
            self._cycles.add(key)
            self.counts.deadlocks += 1
        p = self.pending[robot]
        others = " -> ".join(cycle[1:] + [robot])
        if self._yield_behind(robot, p, cycle):
            self._cycles.discard(key)
            return Answer(True, p.next, reason=f"deadlock {robot} -> {others} broken: the tape behind "
                                               f"{', '.join(c for c in cycle if c != robot)} given up",
                          deadlock=True)
        detour = self._detour(robot, p)
        if detour is not None:
            self.counts.reroutes += 1
            kind = "reroute"
        else:
            detour = self._backoff(robot, p, cycle)
            if detour is None:
                self.counts.unbroken += 1
                self._stuck.add(key)
                return Answer(False, reason=f"{self._held_by(robot, p.needs)} (deadlock {robot} -> {others}; "
                                            f"no way round from {p.at}: another robot of the cycle must give way)",
                              deadlock=True)
            self.counts.backoffs += 1
            kind = "back off"
        nxt = detour[1]
        self._take(robot, p.at, nxt, self._way_out(robot, p.at, nxt))
        self._going_back_for[robot] = (p.at, {o: self.position.get(o, "") for o in cycle if o != robot})
        self._to_and_fro_counted.discard(robot)
        self._cycles.discard(key)
        self._stuck.discard(key)
        return Answer(True, nxt, tuple(detour),
                      f"deadlock {robot} -> {others} broken: {robot} {kind} {' -> '.join(detour)}", deadlock=True)

    def _yield_behind(self, robot: str, p: _Pending, cycle: List[str]) -> bool:
        """When what `robot` waits for is only tape that waiting robots of its cycle keep behind them
        for their turns, they give it up (each then waits for it again before it turns: whoever takes
        it is in its way) and `robot` goes on. Two robots that each kept what the other needs
        otherwise swapped back-offs for ever (test_traffic's tunnels drive, 6 robots)."""
        soft = {r for other in cycle if other != robot for r in self.kept_behind.get(other, ())}
        hard = {r for r in p.needs for h in self.holders.get(r, ()) if h != robot and r not in soft}
        if not soft & set(p.needs) or hard:
            return False
        for other in cycle:
            if other != robot and other in self.kept_behind:
                mine = self.kept_behind.pop(other)
                self.pending[other].needs = self._needs(other, self.pending[other].at, self.pending[other].next)
                self._free(other, mine)
        self.counts.yields += 1
        return self.grant.get(robot) == (p.at, p.next)

    def _parked(self, blockers: Set[str], post: str) -> bool:
        return all(b not in self.pending and b not in self.grant and self.position.get(b) == post for b in blockers)

    def _round_parked(self, robot: str, p: _Pending, blockers: Set[str]) -> Optional[Answer]:
        """A way round the next post when the robots holding it stand on it and asked for no way on (one
        parked after a delivery, or on its dock): no wait-for cycle, but such a robot may stay for
        good, and the robot waiting for it would starve (fleet demo: a carrier stuck before t36 for as
        long as the robot that delivered there stood on it). None: wait (e.g. it is the destination)."""
        if not self._parked(blockers, p.next):
            return None
        detour = self._detour(robot, p)
        if detour is None:
            return None
        self.counts.reroutes += 1
        nxt = detour[1]
        self._take(robot, p.at, nxt, self._way_out(robot, p.at, nxt))
        return Answer(True, nxt, tuple(detour), f"{robot} reroute {' -> '.join(detour)} round "
                                                 f"{', '.join(sorted(blockers))} standing on {p.next}")

    def _step_back(self, robot: str, p: _Pending, blockers: Set[str]) -> Optional[Answer]:
        """When the robot parked on `robot`'s next post has no free post to give way to because its only
        way out passes `robot`'s own post (fleet bench seed 4, first idle: mailbot2 delivered into the
        mailroom, a dead end, and mailbot1, come to collect there, waited on t00, its only exit, for
        the rest of the run), `robot` steps back first: to a free neighbour off the parked robot's way
        out, which is held for the parked robot from now on (so `robot`, asking to go back in, waits
        until the parked robot has come out by it: no to and fro), and the parked robot is asked to
        give way to a post off both of `robot`'s ways (from here and from where it steps back to).
        Only when every way out of the parked robot passes `robot`'s post: one with a free post it can
        reach otherwise, only on `robot`'s way (two robots head on, one of them yet to ask), is waited
        for or moved by the deadlock rules. None when the parked robot is shut in by others too (a
        robot parked beside it: no one step of `robot` frees it)."""
        if not self._parked(blockers, p.next) or len(blockers) != 1:
            return None
        parked = next(iter(blockers))
        way = self._way(p)
        if parked in self.asked_to_give_way or self._aside(parked, p.next, set(way) | {p.at}) is not None:
            return None
        if self._aside(parked, p.next, {p.at}, ignore={robot}) is not None:
            return None     # it has a way out not by `robot`'s post, only on `robot`'s way: `robot` waits
        no_back = self._no_way_back(robot, p.at)
        backs = sorted((n for n in self.map.neighbours(p.at) if n != p.next and n not in no_back
                        and not self._blockers(robot, (edge_resource(p.at, n), post_resource(n)))),
                       key=lambda n: (self.map.edge(p.at, n).cost, n))
        for back in backs:
            ways = set(way) | set(self._way(_Pending(back, p.at, p.destination, ())))
            to = self._aside(parked, p.next, {back}, ignore={robot}, stop_off=ways)
            if to is None:
                continue
            exit_ = plan_route(self.map, p.next, to)     # the way its navigator will take
            taken = {r[1] for r, hs in self.holders.items() if r[0] == "post" and hs - {robot, parked}}
            if back in exit_ or taken & set(exit_):
                continue
            reserved = frozenset([post_resource(n) for n in exit_[1:]] +
                                 [edge_resource(a, b) for a, b in zip(exit_, exit_[1:])])
            for r in reserved:
                self.holders[r].add(parked)
                self.held[parked].add(r)
            self._take(robot, p.at, back, self._way_out(robot, p.at, back))
            self.counts.step_backs += 1
            self._stepped_back[robot] = _StepBack(parked, p.next, p.at, back, to, reserved)
            ask = GiveWay(parked, to, robot, f"{parked} parked on {p.next}, on the way of {robot} "
                                             f"({' -> '.join(way)}), its way out by {p.at}: move to {to}")
            self.asked_to_give_way[parked] = ask
            self._new_give_ways.append(ask)
            self.counts.give_ways += 1
            return Answer(True, back, (p.at, back),
                          f"{robot} steps back {p.at} -> {back} for {parked}, parked on {p.next} with no way out "
                          f"but {p.at}: {parked} to come out by {' -> '.join(exit_)}, then {robot} goes on",
                          step_back=True)
        return None

    def _lapse(self, robot: str) -> None:
        """`robot`'s step back no longer stands (it went elsewhere, or left the tapes): the way out held
        for the parked robot is given up unless that robot has started on it (it holds its own then)."""
        sb = self._stepped_back.pop(robot)
        if self.position.get(sb.parked) == sb.parked_on and sb.parked not in self.grant and sb.parked not in self.pending:
            self._free(sb.parked, (sb.reserved & self.held[sb.parked]) - {post_resource(sb.parked_on)})
        ask = self.asked_to_give_way.get(sb.parked)
        if ask is not None and ask.waiter == robot:
            del self.asked_to_give_way[sb.parked]

    def _parked_posts(self, robot: str) -> Set[str]:
        """Where the other robots stand that asked for no way on (parked)."""
        return {post for other, post in self.position.items()
                if other != robot and other not in self.pending and other not in self.grant}

    def _ask_parked(self, robot: str, p: _Pending, blockers: Set[str]) -> str:
        """When no way round a parked robot exists: ask it to move to the nearest free post off this
        robot's way (once per parked robot until it moves). The text is added to the waiting reason.
        The robot may be parked on the next post or on the one behind, which a turn may overshoot onto
        (fleet bench seed 16: a robot sent aside from t03 to t02 waited there for good to turn
        towards t12, the robot that then delivered to t03 and had nothing more to do parked on it)."""
        if len(blockers) != 1:
            return ""
        parked = next(iter(blockers))
        at = self.position.get(parked, "")
        needed = {r[1] for r in p.needs if r[0] == "post"}
        if at not in needed or not self._parked(blockers, at):
            return ""
        ask = self.asked_to_give_way.get(parked)
        if ask is None:
            way = self._way(p)
            to = self._aside(parked, at, set(way) | {p.at} | needed)
            if to is None:
                return " (it is parked; no free post to move it to)"
            ask = GiveWay(parked, to, robot, f"{parked} parked on {at}, on the way of {robot} "
                                                f"({' -> '.join(way)}{'' if at in way else f', turning by {at}'}): "
                                                f"move to {to}")
            self.asked_to_give_way[parked] = ask
            self._new_give_ways.append(ask)
            self.counts.give_ways += 1
        return f" (asked {parked} to give way to {ask.to})"

    def _aside(self, robot: str, at: str, way: Set[str], ignore: Set[str] = frozenset(),
               stop_off: Set[str] = frozenset()) -> Optional[str]:
        """The nearest post (route cost, ties by name) reachable from `at` without entering `way` or a
        post another robot holds, a dead end only when there is nothing else; None when there is none.
        One Dijkstra search, not A* per post. Not a dead end: the waiter's way goes on past what it
        was told (fleet bench seed 0: a robot parked on t00 was sent into the mailroom, the next post
        of the robot waiting to collect at t00, which could then never deliver there). `ignore`: robots
        whose posts do not count as taken; `stop_off`: posts it may pass but not stop on."""
        taken = {r[1] for r, hs in self.holders.items() if r[0] == "post" and hs - {robot} - set(ignore)}
        avoid = (way | taken) - {at}
        frontier: List[Tuple[float, str]] = [(0.0, at)]
        done: Set[str] = set()
        dead_end: Optional[str] = None
        while frontier:
            cost, post = heapq.heappop(frontier)
            if post in done:
                continue
            if post != at and post not in stop_off:
                if len(self.map.neighbours(post)) > 1:
                    return post
                dead_end = dead_end or post
                continue
            done.add(post)
            for n in self.map.neighbours(post):
                if n not in done and n not in avoid:
                    heapq.heappush(frontier, (cost + self.map.edge(post, n).cost, n))
        return dead_end

    def _no_way_back(self, robot: str, at: str) -> Set[str]:
        """{the post the robot came from} when going back there is a U-turn no single turn makes
        (tapes on both sides of the way back: turn(left) and turn(right) each find another branch
        first, and the robot would leave on a tape it holds no grant for); else empty."""
        back = self.came_from.get(robot)
        if back is None or len(self.map.neighbours(at)) < 3:
            return set()
        return set() if turn_that_reaches(self.map, back, at, back) is not None else {back}

    def _detour(self, robot: str, p: _Pending) -> Optional[List[str]]:
        """A route to its destination round its next post and round the posts robots are parked on
        (round one parked robot into another, then back round that one: fleet bench seed 0, a robot
        went to and fro between t22 and t32 for 800 s)."""
        if not p.destination or p.destination == p.next:
            return None
        avoid = {p.next} | self._no_way_back(robot, p.at) | self._parked_posts(robot) | self._not_back(robot)
        avoid -= {p.at, p.destination}
        try:
            route = plan_route(self.map, p.at, p.destination, avoid=avoid)
        except UnknownPost:
            return None
        if len(route) < 2 or self._blockers(robot, (edge_resource(p.at, route[1]), post_resource(route[1]))):
            return None
        return route

    def _backoff(self, robot: str, p: _Pending, cycle: List[str]) -> Optional[List[str]]:
        """A free neighbour of the robot's post off the others' ways (backing off along the way of the
        robot it faces would only meet it again); any free neighbour when no robot of the cycle has such."""
        strict = self._backoffs(robot, p, cycle, strict=True)
        if not strict and not any(self._backoffs(r, self.pending[r], cycle, strict=True)
                                  for r in cycle if r != robot and r in self.pending):
            strict = self._backoffs(robot, p, cycle, strict=False)
        if not strict:
            return None
        best = min(strict, key=lambda n: (self.map.edge(p.at, n).cost, n))
        return [p.at, best]

    def _backoffs(self, robot: str, p: _Pending, cycle: List[str], strict: bool) -> List[str]:
        ways: Set[str] = set()
        if strict:
            for other in cycle:
                if other != robot and other in self.pending:
                    ways.update(self._way(self.pending[other]))
        back = self._no_way_back(robot, p.at) | self._not_back(robot)
        return [n for n in self.map.neighbours(p.at) if n != p.next and n not in ways and n not in back
                and not self._blockers(robot, (edge_resource(p.at, n), post_resource(n)))]

    def _way(self, p: _Pending) -> List[str]:
        """The posts a waiting robot will pass: its A* route, or just its next post without a destination."""
        if p.destination:
            try:
                return plan_route(self.map, p.at, p.destination)
            except UnknownPost:
                pass
        return [p.at, p.next]
