"""YAML read with the line of every value, so that a schema error can point at file:line.

PyYAML's composer already knows where each node starts; this keeps that in an index keyed by
the value's path (`("posts", 2, "x")`), the same path pydantic gives in an error's `loc`. It also
refuses a key given twice in one mapping, which plain YAML loading silently resolves to the last.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Optional, Tuple

import yaml

Loc = Tuple[Any, ...]


class YamlError(ValueError):
    """Text that is not one YAML document; `line` is 1-based, None when unknown."""

    def __init__(self, line: Optional[int], message: str) -> None:
        self.line, self.message = line, message
        super().__init__(message)


@dataclass(frozen=True)
class Located:
    """A YAML document as plain Python data, with the line where each value (or its key) stands."""
    data: Any
    lines: Dict[Loc, int]

    def line_of(self, loc: Loc) -> Optional[int]:
        """The line of `loc`, or of its nearest enclosing value that is in the file (a missing field)."""
        for n in range(len(loc), -1, -1):
            line = self.lines.get(tuple(loc[:n]))
            if line is not None:
                return line
        return None   # data that came from no file


def load_located(text: str) -> Located:
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return Located(None, {(): 1})
        lines: Dict[Loc, int] = {(): node.start_mark.line + 1}
        _index(node, (), lines)
        return Located(loader.construct_document(node), lines)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        raise YamlError(mark.line + 1 if mark else None, f"not valid YAML: {exc.problem or exc.context}") from None
    except yaml.YAMLError as exc:
        raise YamlError(None, f"not valid YAML: {exc}") from None
    finally:
        loader.dispose()


def _index(node: yaml.Node, loc: Loc, lines: Dict[Loc, int]) -> None:
    if isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            lines[loc + (i,)] = item.start_mark.line + 1
            _index(item, loc + (i,), lines)
    elif isinstance(node, yaml.MappingNode):
        first: Dict[Any, int] = {}
        for key_node, value_node in node.value:
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else None
            line = key_node.start_mark.line + 1   # where `key:` stands, the line a reader looks for
            if key in first:
                raise YamlError(line, f"key '{key}' given twice (first at line {first[key]})")
            first[key] = line
            lines[loc + (key,)] = line
            _index(value_node, loc + (key,), lines)
