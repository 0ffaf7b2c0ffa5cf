"""The map of an environment (post points, edges, tape, docks), loaded and checked from maps/*.yaml.

Every node that needs the map loads it through `load_map`, so a broken file is refused the same way
everywhere: `MapError` names the file, the line and what is wrong, for every problem found. The
file's shape (keys, types, finite numbers, post names that are AgentSpeak atoms) is the schema of
`map_schema`; what needs the whole map (edges between known posts, one map graph) is checked here.

File format (YAML)::

    name: analogue
    posts:                       # name, x, y in metres; qr: the text of its QR code (default: the name)
      - {name: post1, x: 0.0, y: 3.0, qr: post1}
    edges:                       # undirected; cost defaults to the tape length
      - {from: post1, to: post2, cost: 1}
      - {from: post3, to: post4, tape: [[1.5, 1.5], [1.8, 0.7], [1.5, 0.0]]}   # optional polyline
    docks: [post5]               # posts where a dock stands
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from mailbot_common.share import share_dir

from . import map_schema
from .located_yaml import Located, YamlError, load_located

Point = Tuple[float, float]


def maps_dir() -> Path:
    """mailbot_perception's share/maps: the repository's maps/ (linked from the source package) or the installed copy."""
    return share_dir("mailbot_perception") / "maps"


def default_map_path() -> Path:
    """maps/analogue.yaml: the paper's development environment."""
    return maps_dir() / "analogue.yaml"


class MapError(ValueError):
    """A map file that cannot be used; str() is one `file:line: message` line per problem."""

    def __init__(self, path: str, problems: Sequence[Tuple[Optional[int], str]]) -> None:
        self.path, self.problems = path, tuple(problems)
        self.line, self.message = self.problems[0]
        super().__init__("\n".join(f"{path}:{line}: {msg}" if line else f"{path}: {msg}" for line, msg in self.problems))


def _fail(path: str, line: Optional[int], message: str) -> MapError:
    return MapError(path, [(line, message)])


@dataclass(frozen=True)
class Post:
    name: str
    x: float
    y: float
    qr: str
    line: Optional[int] = None   # in its map file; None for a map built from data

    @property
    def xy(self) -> Point:
        return (self.x, self.y)


@dataclass(frozen=True)
class Edge:
    a: str
    b: str
    cost: float
    tape: Tuple[Point, ...]  # from a to b, end points included
    line: Optional[int] = None

    def other(self, name: str) -> str:
        return self.b if name == self.a else self.a

    def tape_from(self, name: str) -> Tuple[Point, ...]:
        """The tape polyline walked starting at post `name`."""
        return self.tape if name == self.a else tuple(reversed(self.tape))

    @property
    def length(self) -> float:
        return sum(math.dist(p, q) for p, q in zip(self.tape, self.tape[1:]))


@dataclass(frozen=True)
class Map:
    name: str
    path: str
    posts: Dict[str, Post]
    edges: Tuple[Edge, ...]
    docks: Tuple[str, ...]
    _adjacent: Dict[str, Tuple[Tuple[str, Edge], ...]] = field(default_factory=dict, repr=False)
    _by_qr: Dict[str, str] = field(default_factory=dict, repr=False)

    @property
    def post_names(self) -> List[str]:
        return list(self.posts)

    @property
    def dock(self) -> Optional[str]:
        return self.docks[0] if self.docks else None

    def post(self, name: str) -> Post:
        return self.posts[name]

    def not_a_post(self, name: str) -> Optional[str]:
        """Why `name` cannot be asked for (with the valid posts, as a user needs them), or None for a post."""
        if name in self.posts:
            return None
        return f"'{name}' is not a post of map '{self.name}'; valid posts: {', '.join(sorted(self.posts))}"

    def neighbours(self, name: str) -> List[str]:
        return [n for n, _ in self._adjacent.get(name, ())]

    def edge(self, a: str, b: str) -> Optional[Edge]:
        for n, e in self._adjacent.get(a, ()):
            if n == b:
                return e
        return None

    def post_for_qr(self, text: str) -> Optional[Post]:
        """The post whose QR code reads `text`, or None for a code that is not of this map."""
        name = self._by_qr.get(text)
        return self.posts[name] if name else None


def load_map(path) -> Map:
    """Read and check a map file; raises MapError (file:line: what, for each problem) for anything unusable."""
    path = str(path)
    try:
        text = Path(path).read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise _fail(path, None, f"cannot read map: {getattr(exc, 'strerror', None) or exc}") from None
    try:
        doc = load_located(text)
    except YamlError as exc:
        raise _fail(path, exc.line, exc.message) from None
    return parse_map(doc, path)


def parse_map(doc, path: str = "<map>") -> Map:
    """Check a map given as YAML data (a `Located` document, or plain data without line numbers)."""
    if not isinstance(doc, Located):
        doc = Located(doc, {})
    spec, problems = map_schema.validate(doc)
    if spec is None:
        raise MapError(path, problems)
    posts = _posts(spec, doc, path)
    edges = _edges(spec, posts, doc, path)
    docks = _docks(spec, posts, doc, path)
    adjacent: Dict[str, List[Tuple[str, Edge]]] = {name: [] for name in posts}
    for e in edges:
        adjacent[e.a].append((e.b, e))
        adjacent[e.b].append((e.a, e))
    _check_connected(posts, adjacent, path)
    return Map(name=spec.name or Path(path).stem, path=path, posts=posts, edges=tuple(edges),
               docks=docks, _adjacent={k: tuple(v) for k, v in adjacent.items()},
               _by_qr={p.qr: p.name for p in posts.values()})


def _posts(spec: map_schema.MapFile, doc: Located, path: str) -> Dict[str, Post]:
    posts: Dict[str, Post] = {}
    qrs: Dict[str, str] = {}
    for i, entry in enumerate(spec.posts):
        line = doc.line_of(("posts", i, "name"))
        if entry.name in posts:
            first = posts[entry.name].line
            raise _fail(path, line, f"duplicate post name '{entry.name}'" + (f" (first at line {first})" if first else ""))
        qr = entry.qr if entry.qr is not None else entry.name
        if qr in qrs:
            raise _fail(path, doc.line_of(("posts", i, "qr")),
                        f"post '{entry.name}': QR text '{qr}' already marks post '{qrs[qr]}'")
        qrs[qr] = entry.name
        posts[entry.name] = Post(entry.name, entry.x, entry.y, qr, line)
    return posts


def _edges(spec: map_schema.MapFile, posts: Dict[str, Post], doc: Located, path: str) -> List[Edge]:
    edges: List[Edge] = []
    seen: Dict[frozenset, Optional[int]] = {}
    for i, entry in enumerate(spec.edges):
        line = doc.line_of(("edges", i))
        for key, name in (("from", entry.a), ("to", entry.b)):
            if name not in posts:
                raise _fail(path, doc.line_of(("edges", i, key)), f"edge #{i + 1}: unknown post '{name}'")
        a, b = entry.a, entry.b
        if a == b:
            raise _fail(path, line, f"edge #{i + 1}: joins post '{a}' to itself")
        ends = frozenset((a, b))
        if ends in seen:
            raise _fail(path, line, f"duplicate edge {a}-{b}" + (f" (first at line {seen[ends]})" if seen[ends] else ""))
        seen[ends] = line
        tape = _tape(entry, posts[a], posts[b], path, doc.line_of(("edges", i, "tape")))
        cost = entry.cost if entry.cost is not None else Edge(a, b, 0.0, tape).length
        if cost <= 0:
            raise _fail(path, line, f"edge {a}-{b}: posts {a} and {b} stand at the same place (length 0)")
        edges.append(Edge(a, b, cost, tape, line))
    return edges


def _tape(entry: map_schema.EdgeEntry, a: Post, b: Post, path: str, line: int) -> Tuple[Point, ...]:
    if entry.tape is None:
        return (a.xy, b.xy)
    points = [(p[0], p[1]) for p in entry.tape]
    for end, post in ((points[0], a), (points[-1], b)):
        if math.dist(end, post.xy) > 0.05:
            which = "first" if post is a else "last"
            raise _fail(path, line, f"edge {a.name}-{b.name}: tape must run from {a.name} {a.xy} to {b.name} "
                                    f"{b.xy}; its {which} point is {end}")
    points[0], points[-1] = a.xy, b.xy
    return tuple(points)


def _docks(spec: map_schema.MapFile, posts: Dict[str, Post], doc: Located, path: str) -> Tuple[str, ...]:
    for i, name in enumerate(spec.docks):
        if name not in posts:
            raise _fail(path, doc.line_of(("docks", i)), f"dock at unknown post '{name}'")
        if name in spec.docks[:i]:
            raise _fail(path, doc.line_of(("docks", i)), f"dock '{name}' listed twice")
    return tuple(spec.docks)


def _check_connected(posts: Dict[str, Post], adjacent: Dict[str, List[Tuple[str, Edge]]], path: str) -> None:
    start = next(iter(posts))
    reached = {start}
    frontier = [start]
    while frontier:
        for n, _ in adjacent[frontier.pop()]:
            if n not in reached:
                reached.add(n)
                frontier.append(n)
    for name, post in posts.items():
        if name not in reached:
            raise _fail(path, post.line, f"post '{name}' is unreachable from '{start}' (no edge path)")

def bearing(frm: Point, to: Point) -> float:
    """Angle of the vector frm->to in radians, counter-clockwise from +x (the map frame's convention)."""
    return math.atan2(to[1] - frm[1], to[0] - frm[0])


