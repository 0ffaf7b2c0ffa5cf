"""What an agent's world offers it: the actions its body accepts, the percepts and messages it sends.

`check_asl --lint` reads a program against these (`jasonpy.lint`). Each part of a robot describes
its own side in a YAML file kept beside its code (mailbot: the action translator's `actions.yaml`,
the perception nodes' `percepts.yaml`, the user interface's `messages.yaml`); any number of files
merge into one `Manifest`. The format, every section optional:

    actions:                      # what the body executes: name/arity -> one spec per argument
      drive/1: [[forward, left, right, stop, spiral]]
      setDestination/1: [atom]
    percepts:                     # what the perception nodes publish (by: who, for the messages)
      line/1: {args: [[center, left, right, across, lost]], by: sensor_node}
    achieve:                      # messages other agents send: goals they post ...
      collectAndDeliverMail/2: [atom, atom]
    tell:                         # ... and beliefs they add
      dockStation/1: [atom]

An argument spec is a list of the atoms (or numbers) it may be, or one of `atom`, `number`, `any`.
A malformed file is refused with `file:line: what` (ManifestError). Reading YAML needs PyYAML
(`pip install jasonpy[lint]`); the interpreter itself needs nothing.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Tuple, Union

SECTIONS = ("actions", "percepts", "achieve", "tell")
KINDS = ("atom", "number", "any")

ArgSpec = Union[str, Tuple[str, ...]]     # a kind, or the values it may take (as Jason prints them)


class ManifestError(Exception):
    """A manifest that cannot be read, as `file:line: what`."""


@dataclass(frozen=True)
class Entry:
    name: str
    args: Tuple[ArgSpec, ...]
    by: str            # who offers it (a node), or the file it comes from
    file: str
    line: int

    @property
    def indicator(self) -> str:
        return f"{self.name}/{len(self.args)}"

    def refusal(self, index: int, value: str) -> Optional[str]:
        """Why `value` (a ground argument as printed) is not what argument `index` takes, or None."""
        spec = self.args[index]
        if spec == "any":
            return None
        if spec == "atom":
            return None if _is_atom(value) else f"argument {index + 1} of {self.indicator} must be an atom"
        if spec == "number":
            return None if _is_number(value) else f"argument {index + 1} of {self.indicator} must be a number"
        if value in spec:
            return None
        return f"argument {index + 1} of {self.indicator} is one of {', '.join(spec)}"


@dataclass
class Manifest:
    sections: Dict[str, Dict[Tuple[str, int], Entry]] = field(
        default_factory=lambda: {s: {} for s in SECTIONS})
    files: List[str] = field(default_factory=list)

    def has(self, section: str) -> bool:
        return any(section in self._declared.get(f, ()) for f in self.files)

    def __post_init__(self) -> None:
        self._declared: Dict[str, Tuple[str, ...]] = {}

    def get(self, section: str, name: str, arity: int) -> Optional[Entry]:
        return self.sections[section].get((name, arity))

    def entries(self, section: str) -> List[Entry]:
        return list(self.sections[section].values())

    def names(self, section: str) -> Dict[str, List[Entry]]:
        out: Dict[str, List[Entry]] = {}
        for e in self.sections[section].values():
            out.setdefault(e.name, []).append(e)
        return out

    def add_file(self, path: Path) -> None:
        root = _compose(path)
        declared = []
        if root is not None:
            if not _is_mapping(root):
                raise _err(path, root, "a manifest is a mapping of sections (" + ", ".join(SECTIONS) + ")")
            for key, value in root.value:
                section = key.value
                if section not in SECTIONS:
                    raise _err(path, key, f"unknown section '{section}' (sections: {', '.join(SECTIONS)})")
                declared.append(section)
                self._add_section(path, section, value)
        self.files.append(str(path))
        self._declared[str(path)] = tuple(declared)

    def _add_section(self, path: Path, section: str, node) -> None:
        if _is_null(node):
            return
        if not _is_mapping(node):
            raise _err(path, node, f"'{section}' maps name/arity to its arguments")
        for key, value in node.value:
            name, arity = _indicator(path, key)
            by = str(path)
            args_node = value
            if _is_mapping(value):
                fields = {k.value: v for k, v in value.value}
                unknown = sorted(set(fields) - {"args", "by"})
                if unknown:
                    raise _err(path, value, f"{key.value}: unknown key '{unknown[0]}' (keys: args, by)")
                if "args" not in fields:
                    raise _err(path, value, f"{key.value}: 'args' is missing")
                args_node = fields["args"]
                if "by" in fields:
                    by = str(fields["by"].value)
            args = _args(path, key.value, args_node)
            if len(args) != arity:
                raise _err(path, args_node, f"{key.value} has {len(args)} argument specs, not {arity}")
            if (name, arity) in self.sections[section]:
                raise _err(path, key, f"{key.value} is given twice in '{section}'")
            self.sections[section][(name, arity)] = Entry(name, args, by, str(path), key.start_mark.line + 1)


def load(paths: Iterable[Union[str, Path]]) -> Manifest:
    m = Manifest()
    for p in paths:
        m.add_file(Path(p))
    return m


# -- YAML with positions ------------------------------------------------------------------------

def _compose(path: Path):
    try:
        import yaml
    except ImportError:  # pragma: no cover - the interpreter runs without it
        raise ManifestError(f"{path}: reading a manifest needs PyYAML (pip install jasonpy[lint])")
    try:
        text = path.read_text()
    except OSError as exc:
        raise ManifestError(f"{path}: cannot read manifest: {exc.strerror or exc}")
    try:
        return yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark is not None else 1
        raise ManifestError(f"{path}:{line}: not YAML: {getattr(exc, 'problem', exc)}")


def _err(path: Path, node, what: str) -> ManifestError:
    return ManifestError(f"{path}:{node.start_mark.line + 1}: {what}")


def _is_mapping(node) -> bool:
    return node.tag == "tag:yaml.org,2002:map"


def _is_null(node) -> bool:
    return node.tag == "tag:yaml.org,2002:null"


def _indicator(path: Path, key) -> Tuple[str, int]:
    text = str(key.value)
    name, slash, arity = text.rpartition("/")
    if not slash or not arity.isdigit() or not _is_atom(name):
        raise _err(path, key, f"'{text}' is not name/arity (e.g. drive/1)")
    return name, int(arity)


def _args(path: Path, what: str, node) -> Tuple[ArgSpec, ...]:
    if node.tag != "tag:yaml.org,2002:seq":
        raise _err(path, node, f"{what}: the arguments are a list (one spec per argument)")
    out: List[ArgSpec] = []
    for arg in node.value:
        if arg.tag == "tag:yaml.org,2002:seq":
            values = tuple(_value(path, v) for v in arg.value)
            if not values:
                raise _err(path, arg, f"{what}: an argument's list of values is empty")
            out.append(values)
        elif arg.tag == "tag:yaml.org,2002:str" and arg.value in KINDS:
            out.append(arg.value)
        else:
            raise _err(path, arg, f"{what}: an argument is a list of values or one of {', '.join(KINDS)}, "
                                  f"not '{arg.value}'")
    return tuple(out)


def _value(path: Path, node) -> str:
    if node.tag not in ("tag:yaml.org,2002:str", "tag:yaml.org,2002:int", "tag:yaml.org,2002:float"):
        raise _err(path, node, "a value is an atom or a number")
    text = str(node.value)
    if not (_is_atom(text) or _is_number(text)):
        raise _err(path, node, f"'{text}' is neither an atom nor a number")
    return text


def _is_atom(text: str) -> bool:
    return bool(text) and text[0].islower() and text.isascii() and all(c.isalnum() or c == "_" for c in text)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
