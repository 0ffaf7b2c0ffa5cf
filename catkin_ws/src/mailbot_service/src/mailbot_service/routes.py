"""Trip costs for the dispatcher, from the navigator's own A* (mailbot_perception.navigation).

The cost of a route is the sum of its edges' map costs, the quantity A* minimises. Costs are
cached per (from, to): a map is fixed while the dispatcher runs, so each pair is planned once.
"""
from __future__ import annotations

from typing import Dict, Iterable, Optional, Tuple

from mailbot_perception.maps import Map
from mailbot_perception.navigation import plan_route


class RouteCosts:
    def __init__(self, map_: Map) -> None:
        self.map = map_
        self._cache: Dict[Tuple[str, str], float] = {}
        self._routes: Dict[Tuple[str, str], Tuple[str, ...]] = {}

    def cost(self, start: str, goal: str) -> float:
        """The A* route cost from start to goal (0 when they are the same post); UnknownPost for a name off the map."""
        key = (start, goal)
        found = self._cache.get(key)
        if found is None:
            route = tuple(plan_route(self.map, start, goal))
            found = sum(self.map.edge(a, b).cost for a, b in zip(route, route[1:]))
            self._cache[key] = self._cache[(goal, start)] = found   # edges are undirected
            self._routes[key], self._routes[(goal, start)] = route, tuple(reversed(route))
        return found

    def route(self, start: str, goal: str) -> Tuple[str, ...]:
        """The A* route whose cost `cost` gives (planned once, as the cost)."""
        if (start, goal) not in self._routes:
            self.cost(start, goal)
        return self._routes[(start, goal)]

    def warm(self, max_posts: int = 200) -> int:
        """Plan every pair now (tunnels: 741 routes in well under a second), so that no decision waits
        for A*; maps larger than max_posts stay lazy. How many pairs were planned."""
        names = sorted(self.map.posts)
        if len(names) > max_posts:
            return 0
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                self.cost(a, b)
        return len(names) * (len(names) - 1) // 2

    def nearest(self, start: str, candidates: Iterable[str]) -> Optional[str]:
        """The candidate post cheapest to reach from start (ties by name), None when there is none."""
        best = min(((self.cost(start, c), c) for c in candidates), default=None)
        return best[1] if best else None
