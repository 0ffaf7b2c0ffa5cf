"""The navigator's rule: A* routes and the heading -> direction answer, on both maps."""
import math
import re
from pathlib import Path

import pytest
from jasonpy.wire import WireError

from mailbot_perception.maps import default_map_path, load_map, parse_map
from mailbot_perception.navigation import (NO_DESTINATION, Navigator, UnknownPost, direction_for_turn,
                                           parse_destination, parse_post_point, plan_route, route_points)

REPO = Path(__file__).resolve().parents[4]


@pytest.fixture(scope="module")
def analogue():
    return load_map(default_map_path())


@pytest.fixture(scope="module")
def tunnels():
    return load_map(REPO / "maps" / "tunnels.yaml")


@pytest.mark.parametrize("dest, previous, current, expected", [
    ("post2", "post4", "post3", "left"),     # the paper navigator's own cases
    ("post2", "post5", "post3", "right"),
    ("post5", "post4", "post3", "forward"),
    ("post3", "post1", "post2", "left"),
    ("post4", "post3", "post2", "behind"),   # must go back the way it came
    ("post1", "post3", "post2", "right"),
    ("post3", "post2", "post3", "arrived"),
    ("post4", "unknown", "post1", "forward"),
])
def test_analogue_map_answers(analogue, dest, previous, current, expected):
    nav = Navigator(analogue)
    nav.set_destination(dest)
    d = nav.direction(current, previous)
    assert d.literal == f"direction({dest},{expected})"


def test_no_destination_is_unknown_unknown(analogue):
    assert Navigator(analogue).direction("post3", "post2") == NO_DESTINATION
    assert NO_DESTINATION.literal == "direction(unknown,unknown)"


def test_a_destination_that_is_not_a_post_keeps_the_old_one(analogue):
    nav = Navigator(analogue)
    nav.set_destination("post4")
    with pytest.raises(UnknownPost, match="post9"):
        nav.set_destination("post9")
    assert nav.destination == "post4"


@pytest.mark.parametrize("clockwise_deg, expected", [
    (0, "forward"), (44, "forward"), (46, "right"), (90, "right"), (134, "right"), (136, "behind"),
    (180, "behind"), (224, "behind"), (226, "left"), (270, "left"), (314, "left"), (316, "forward"),
    (-90, "left"), (450, "right"),
])
def test_angle_bands(clockwise_deg, expected):
    heading = math.radians(30.0)  # any heading: only the difference counts
    assert direction_for_turn(heading, heading - math.radians(clockwise_deg)) == expected


def test_astar_route_is_the_cheapest_on_the_tunnels(tunnels):
    route = plan_route(tunnels, "mailroom", "lab")
    assert route[0] == "mailroom" and route[-1] == "lab"
    for a, b in zip(route, route[1:]):
        assert tunnels.edge(a, b) is not None
    cost = sum(tunnels.edge(a, b).cost for a, b in zip(route, route[1:]))
    assert math.isclose(cost, _dijkstra(tunnels, "mailroom", "lab"))


def test_every_pair_on_the_tunnels_gets_an_optimal_route(tunnels):
    names = list(tunnels.posts)[::5]
    for a in names:
        for b in names:
            route = plan_route(tunnels, a, b)
            cost = sum(tunnels.edge(x, y).cost for x, y in zip(route, route[1:]))
            assert math.isclose(cost, _dijkstra(tunnels, a, b)), (a, b, route)


def test_tunnels_answers_follow_the_grid(tunnels):
    # t11 (2,2): arriving from t10 (0,2) heading +x; t21 is at (2,4), i.e. to the left (+y).
    nav = Navigator(tunnels)
    nav.set_destination("t21")
    assert nav.direction("t11", "t10").direction == "left"
    nav.set_destination("t01")
    assert nav.direction("t11", "t10").direction == "right"
    nav.set_destination("t10")
    assert nav.direction("t11", "t10").direction == "behind"
    assert nav.direction("t10", "t11").direction == "arrived"


def test_curved_tape_sets_heading_and_leg_at_the_post():
    # post b is reached along a tape that arrives heading -y although a->b is +x: the robot is
    # facing -y at b, so going on to c (+x from b) is a left turn, not forward.
    doc = {"posts": [{"name": "a", "x": 0.0, "y": 0.0}, {"name": "b", "x": 2.0, "y": 0.0},
                     {"name": "c", "x": 4.0, "y": 0.0}],
           "edges": [{"from": "a", "to": "b", "tape": [[0.0, 0.0], [2.0, 1.0], [2.0, 0.0]]},
                     {"from": "b", "to": "c"}]}
    m = parse_map(doc)
    nav = Navigator(m)
    nav.set_destination("c")
    assert nav.direction("b", "a").direction == "left"
    assert route_points(m, ["a", "b", "c"]) == [(0.0, 0.0), (2.0, 1.0), (2.0, 0.0), (4.0, 0.0)]


def _dijkstra(m, start, goal):
    import heapq
    best = {start: 0.0}
    queue = [(0.0, start)]
    while queue:
        d, n = heapq.heappop(queue)
        if n == goal:
            return d
        if d > best[n]:
            continue
        for nb in m.neighbours(n):
            nd = d + m.edge(n, nb).cost
            if nd < best.get(nb, math.inf):
                best[nb] = nd
                heapq.heappush(queue, (nd, nb))
    return math.inf


# -- the navigator's wire: postPoint and setDestination messages ------------------------------------

@pytest.mark.parametrize("text, expected", [
    ("postPoint(post3,post2)", ("post3", "post2")),
    ("postPoint(post3, unknown)", ("post3", "unknown")),
    ('postPoint("post3",post2)', ("post3", "post2")),
])
def test_post_point_messages_are_read_with_the_agent_parser(text, expected):
    assert parse_post_point(text) == expected


@pytest.mark.parametrize("text, why", [
    ("postPoint(post3)", "expected postPoint"),
    ("direction(post3,left)", "expected postPoint"),
    ("postPoint(Post3,post2)", "the variable Post3"),
    ("postPoint(post3,f(x))", "argument 2 must be an atom"),
    ("postPoint(post3,post2", "does not parse"),
])
def test_malformed_post_points_are_refused_with_the_reason(text, why):
    with pytest.raises(WireError, match=re.escape(why)):
        parse_post_point(text)


def test_destination_is_a_post_name_bare_or_quoted_and_nothing_else():
    assert parse_destination("post4") == "post4"
    assert parse_destination(' "post4" ') == "post4"
    for bad in ("Post4", "post 4", "setDestination(post4)", ""):
        with pytest.raises(WireError):
            parse_destination(bad)


def test_facing_on_the_first_post_is_snapped_to_its_nearest_tape(analogue):
    nav = Navigator(analogue)
    nav.set_destination("post4")                      # south of post3
    nav.on_facing("facing(post3,172)")                # a few degrees off the tape west, to post2
    assert nav.direction("post3").direction == "left"
    nav.on_facing("facing(post3,95)")                 # north, to post5: post4 is behind it
    assert nav.direction("post3").direction == "behind"
    nav.on_facing("facing(post3,45)")                 # between two tapes: no tape it faces along
    assert nav.direction("post3").direction == "forward"
    nav.on_facing("facing(post2,180)")                # said of another post: not used at post3
    assert nav.direction("post3").direction == "forward"
    nav.on_facing("facing(post3,180)")                # west: left to post4, but...
    assert nav.direction("post3", "post2").direction == "right"     # ...a known arrival (east) wins


@pytest.mark.parametrize("text", ["facing(post9,90)", "facing(post3,west)", "facing(post3)", "postPoint(post3,post2)"])
def test_malformed_facing_is_refused_and_the_old_one_kept(analogue, text):
    nav = Navigator(analogue)
    nav.on_facing("facing(post3,180)")
    with pytest.raises((WireError, UnknownPost)):
        nav.on_facing(text)
    assert nav.facing == ("post3", math.pi)

