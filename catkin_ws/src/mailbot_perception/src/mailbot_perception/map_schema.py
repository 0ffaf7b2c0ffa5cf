"""The map file's schema: which keys, which types, as strict pydantic models.

Strict so that YAML's guesses do not slip through: `name: 1` is a number, not a name; `x: .nan`
and `x: .inf` are not positions; `dokcs:` is a typo, not an extension. Post names travel to the
agent inside perception literals (`postPoint(post3,post2)`), so each must read back as one atom
through the interpreter's own literal reader: `Lab` would be a variable, `post 1` two tokens.

`problems()` turns a pydantic error into `(line, message)` pairs in the map's own words; what
needs the whole map (edges to unknown posts, reachability) is checked by `maps.py` afterwards.
"""
from __future__ import annotations

import difflib
from typing import Annotated, Any, List, Optional, Tuple

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationError

from jasonpy import wire

from .located_yaml import Located, Loc


def atom_problem(name: str) -> Optional[str]:
    """Why `name` cannot stand as an atom in a perception literal, or None when it can."""
    try:
        wire.atom(name)
    except wire.WireError as err:
        return str(err)
    return None


def _atom(name: str) -> str:
    problem = atom_problem(name)
    if problem:
        raise ValueError(problem)
    return name


PostName = Annotated[str, AfterValidator(_atom)]
Point = Annotated[List[float], Field(min_length=2, max_length=2)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


class PostEntry(_Strict):
    name: PostName
    x: float
    y: float
    qr: Optional[Annotated[str, Field(min_length=1)]] = None   # default: the post's name


class EdgeEntry(_Strict):
    a: PostName = Field(alias="from")
    b: PostName = Field(alias="to")
    cost: Optional[Annotated[float, Field(gt=0)]] = None      # default: the tape's length
    tape: Optional[Annotated[List[Point], Field(min_length=2)]] = None


class MapFile(_Strict):
    name: Optional[str] = None                                  # default: the file's stem
    posts: Annotated[List[PostEntry], Field(min_length=1)]
    edges: Annotated[List[EdgeEntry], Field(min_length=1)]
    docks: List[PostName] = []


# which model, in the map's words, holds the keys at a path (list indices left out)
_ENTRIES = {(): (MapFile, "a map"), ("posts",): (PostEntry, "a post"), ("edges",): (EdgeEntry, "an edge")}
_KINDS = ((bool, "a boolean"), (int, "a number"), (float, "a number"), (str, "a string"), (list, "a list"),
          (dict, "a mapping"), (type(None), "empty"))


def validate(doc: Located) -> Tuple[Optional[MapFile], List[Tuple[Optional[int], str]]]:
    """The validated file, or (None, every schema problem as (line, message), in file order)."""
    try:
        return MapFile.model_validate(doc.data), []
    except ValidationError as exc:
        found = {(doc.line_of(e["loc"]), _message(doc.data, e)) for e in exc.errors()}
        return None, sorted(found, key=lambda p: (p[0] or 0, p[1]))


def _message(data: Any, err: dict) -> str:
    loc: Loc = tuple(err["loc"])
    kind = err["type"]
    if not loc:
        return "a map is a mapping with 'posts' and 'edges'"
    where, field = _where(data, loc)
    if kind == "missing":
        return f"{where}missing field '{field}'"
    if kind == "extra_forbidden":
        return f"{where}unknown key '{field}'{_suggest(field, loc)}"
    if field == "tape" and len(loc) > 3:
        return f"{where}tape point {loc[3] + 1} must be [x, y], two finite numbers, not {_at(data, loc[:4])!r}"
    value = err.get("input")
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        what = "a post {name: ..., x: ..., y: ...}" if loc[0] == "posts" else "an edge {from: ..., to: ...}"
        return f"{where}expected {what}, not {_kind(value)}"
    if kind in ("float_type", "finite_number", "float_parsing"):
        return f"{where}'{field}' must be a finite number, not {value!r}{_as_text_hint(value)}"
    if kind == "string_type":
        return f"{where}'{field}' must be a string, not {_kind(value)} ({value!r})"
    if kind == "list_type":
        return f"{where}'{field}' must be a list, not {_kind(value)}"
    if kind == "too_short":
        return f"{where}'{field}' needs at least {err['ctx']['min_length']} entries"
    if kind == "string_too_short":
        return f"{where}'{field}' must not be empty"
    if kind == "greater_than":
        return f"{where}'{field}' must be positive, not {value!r}"
    if kind == "value_error":
        return f"{where}{err['ctx']['error']}" if field == "name" else f"{where}'{field}': {err['ctx']['error']}"
    return f"{where}'{field}': {err['msg']}"


def _where(data: Any, loc: Loc) -> Tuple[str, Any]:
    """('post 'a': ', 'x') for loc ('posts', 0, 'x'): the entry in the map's words, and the field."""
    if len(loc) >= 2 and loc[0] in ("posts", "edges") and isinstance(loc[1], int):
        entry = _at(data, loc[:2])
        field = loc[2] if len(loc) > 2 else loc[0]
        if loc[0] == "posts":
            name = entry.get("name") if isinstance(entry, dict) else None
            return (f"post '{name}': " if isinstance(name, str) else f"post #{loc[1] + 1}: "), field
        ends = [entry.get(k) for k in ("from", "to")] if isinstance(entry, dict) else []
        if all(isinstance(e, str) for e in ends) and ends:
            return f"edge {ends[0]}-{ends[1]}: ", field
        return f"edge #{loc[1] + 1}: ", field
    if len(loc) >= 2 and loc[0] == "docks":
        return "", "docks"
    return "", loc[0]


def _suggest(key: Any, loc: Loc) -> str:
    """The likely intended key, and the keys there are: ` (did you mean 'docks'?); a map has ...`."""
    model, noun = _ENTRIES.get(tuple(k for k in loc[:-1] if not isinstance(k, int)), _ENTRIES[()])
    allowed = [f.alias or name for name, f in model.model_fields.items()]
    close = difflib.get_close_matches(str(key), allowed, n=1, cutoff=0.6)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    return f"{hint}; {noun} has {', '.join(allowed)}"


def _as_text_hint(value: Any) -> str:
    """YAML 1.1 reads `1e3` (no dot) as text: say so, since it looks like a number to anyone."""
    try:
        number = float(value) if isinstance(value, str) else None
    except ValueError:
        return ""
    return f" (YAML reads {value} as text: write {number!r})" if number is not None else ""


def _at(data: Any, loc: Loc) -> Any:
    for k in loc:
        try:
            data = data[k]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def _kind(value: Any) -> str:
    return next((name for t, name in _KINDS if isinstance(value, t)), type(value).__name__)
