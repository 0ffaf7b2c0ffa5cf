"""AgentSpeak terms (atoms, structures, variables, numbers, strings, lists, expressions) as Jason prints and orders them."""
from __future__ import annotations

import itertools
import math
from typing import Iterable, Optional, Tuple


class Term:
    """Base of every term; immutable values (annotations included) so they can be shared freely."""
    __slots__ = ()
    # the namespace: only variables and literals have one (their own slot); any term can be asked
    ns = None

    def is_ground(self) -> bool:
        return True


class Var(Term):
    """A variable; `ns` is the namespace written before it (`NS::X`, `ns::X`): None for the default
    one. A variable of the default namespace never takes a literal of another (Jason's bind)."""
    __slots__ = ("name", "ns")

    def __init__(self, name: str, ns: Optional[Term] = None) -> None:
        self.name = name
        self.ns = ns

    def __eq__(self, other) -> bool:
        return type(other) is Var and other.name == self.name

    def __hash__(self) -> int:
        return hash(self.name) ^ 0x5A5A

    def __repr__(self) -> str:
        return self.name if self.ns is None else f"{self.ns}::{self.name}"

    __str__ = __repr__

    def is_ground(self) -> bool:
        return False


class AnnVar(Term):
    """A variable with annotations, `G[error(E)]`: matches a literal that has those annotations
    and is bound to the literal without them (as Jason's `-!G[error(E)]` plans do)."""
    __slots__ = ("name", "annots")

    def __init__(self, name: str, annots: Tuple[Term, ...]) -> None:
        self.name = name
        self.annots = annots

    def __eq__(self, other) -> bool:
        return type(other) is AnnVar and other.name == self.name and other.annots == self.annots

    def __hash__(self) -> int:
        return hash((self.name, self.annots))

    def __repr__(self) -> str:
        return term_str(self)

    __str__ = __repr__

    def is_ground(self) -> bool:
        return False


class AnnTail(Term):
    """The tail variable of an annotation list, `T` in `p[a|T]`: always the last annotation, it
    stands for the annotations the other side has beyond the listed ones (Jason's Pred tail)."""
    __slots__ = ("name",)

    def __init__(self, name: str) -> None:
        self.name = name

    def __eq__(self, other) -> bool:
        return type(other) is AnnTail and other.name == self.name

    def __hash__(self) -> int:
        return hash(("|", self.name))

    def __repr__(self) -> str:
        return "|" + self.name

    __str__ = __repr__

    def is_ground(self) -> bool:
        return False


_fresh = itertools.count(1)


def fresh_var(base: str = "") -> Var:
    """A variable no program text can name (Jason's UnnamedVar)."""
    return Var(f"_{next(_fresh)}{base}")


class Struct(Term):
    """Atom (no args), structure or literal; `neg` is strong negation `~`; annots is a sorted tuple;
    `ns` the namespace (`ns::b`): None for the default one, an atom, or a variable (`X::b`)."""
    __slots__ = ("functor", "args", "annots", "neg", "_h", "ns")

    def __init__(self, functor: str, args: Tuple[Term, ...] = (), annots: Tuple[Term, ...] = (),
                 neg: bool = False, ns: Optional[Term] = None) -> None:
        self.functor = functor
        self.args = args
        self.annots = annots
        self.neg = neg
        self._h = None
        self.ns = ns

    def __eq__(self, other) -> bool:
        if self is other:
            return True
        return (type(other) is Struct and other.functor == self.functor and other.neg == self.neg
                and other.args == self.args and other.annots == self.annots
                and (other.ns is self.ns or other.ns == self.ns))

    def __hash__(self) -> int:
        h = self._h
        if h is None:
            h = self._h = hash((self.functor, self.args, self.neg))
        return h

    def key(self):
        """Identity ignoring annotations (Jason's equalsAsStructure)."""
        if self.ns is None:
            return (self.functor, self.neg, self.args)
        return (self.functor, self.neg, self.args, self.ns)

    @property
    def pi(self):
        if self.ns is None:
            return (self.functor, len(self.args), self.neg)
        return (self.functor, len(self.args), self.neg, self.ns)

    def is_ground(self) -> bool:
        for a in self.args:
            if not a.is_ground():
                return False
        for a in self.annots:
            if not a.is_ground():
                return False
        return self.ns is None or type(self.ns) is Struct

    def with_annots(self, annots: Tuple[Term, ...]) -> "Struct":
        return Struct(self.functor, self.args, annots, self.neg, self.ns)

    def with_ns(self, ns: Optional[Term]) -> "Struct":
        """The same literal in namespace ns (None, or the atom `default`: the default one)."""
        if type(ns) is Struct and ns.functor == "default" and not ns.args:
            ns = None
        return Struct(self.functor, self.args, self.annots, self.neg, ns)

    def add_annots(self, extra: Iterable[Term]) -> "Struct":
        return self.with_annots(merge_annots(self.annots, extra))

    def has_source(self) -> bool:
        for a in self.annots:
            if type(a) is Struct and a.functor == "source" and len(a.args) == 1:
                return True
        return False

    def sources(self):
        return [a.args[0] for a in self.annots
                if type(a) is Struct and a.functor == "source" and len(a.args) == 1]

    def is_atom(self) -> bool:
        return not self.args and not self.annots and not self.neg

    def __repr__(self) -> str:
        return term_str(self)

    __str__ = __repr__


class Num(Term):
    """Every number is a double, as in Jason; integral ones print without a decimal point."""
    __slots__ = ("val",)

    def __init__(self, val: float) -> None:
        self.val = float(val)

    def __eq__(self, other) -> bool:
        return type(other) is Num and (other.val == self.val or (self.val != self.val and other.val != other.val))

    def __hash__(self) -> int:
        return hash(self.val)

    def __repr__(self) -> str:
        return num_str(self.val)

    __str__ = __repr__


class Str(Term):
    __slots__ = ("val",)

    def __init__(self, val: str) -> None:
        self.val = val

    def __eq__(self, other) -> bool:
        return type(other) is Str and other.val == self.val

    def __hash__(self) -> int:
        return hash(self.val) ^ 0x33

    def __repr__(self) -> str:
        return '"' + self.val + '"'

    __str__ = __repr__


class Cons(Term):
    __slots__ = ("head", "tail")

    def __init__(self, head: Term, tail: Term) -> None:
        self.head = head
        self.tail = tail

    def __eq__(self, other) -> bool:
        return type(other) is Cons and other.head == self.head and other.tail == self.tail

    def __hash__(self) -> int:
        return hash((self.head, self.tail))

    def is_ground(self) -> bool:
        t = self
        while type(t) is Cons:
            if not t.head.is_ground():
                return False
            t = t.tail
        return t.is_ground()

    def __repr__(self) -> str:
        return term_str(self)

    __str__ = __repr__


class NilType(Term):
    __slots__ = ()

    def __eq__(self, other) -> bool:
        return other is self

    def __hash__(self) -> int:
        return 7919

    def __repr__(self) -> str:
        return "[]"

    __str__ = __repr__


NIL = NilType()


def make_list(items: Iterable[Term], tail: Term = NIL) -> Term:
    out = tail
    for t in reversed(list(items)):
        out = Cons(t, out)
    return out


def list_items(t: Term):
    """Items of a proper list, or None when `t` is not a closed list."""
    out = []
    while type(t) is Cons:
        out.append(t.head)
        t = t.tail
    return out if t is NIL else None


class OpNode(Term):
    """An operator applied to operands: `a op b`, or a prefix operator (`-X`, `not F`) with b None.

    Arith, Rel and Log differ only in which operators they hold and how Jason prints and evaluates
    them, so equality, hashing, groundness and rebuilding live here once.
    """
    __slots__ = ("op", "a", "b")

    def __init__(self, op: str, a: Term, b: Optional[Term] = None) -> None:
        self.op = op
        self.a = a
        self.b = b

    def __eq__(self, other) -> bool:
        return (type(other) is type(self) and other.op == self.op and other.a == self.a
                and other.b == self.b)

    def __hash__(self) -> int:
        return hash((self.op, self.a, self.b))

    def is_ground(self) -> bool:
        return self.a.is_ground() and (self.b is None or self.b.is_ground())

    def map(self, fn, *extra) -> "OpNode":
        """The same node over `fn(operand, *extra)` (capply, variable renaming)."""
        b = self.b
        return type(self)(self.op, fn(self.a, *extra), fn(b, *extra) if b is not None else None)

    def __repr__(self) -> str:
        return term_str(self)

    __str__ = __repr__


class Arith(OpNode):
    """Arithmetic expression: + - * / div mod **, or unary `-` (b None)."""
    __slots__ = ()


class Rel(OpNode):
    """Relational expression: = == \\== < <= > >= =.."""
    __slots__ = ()


class Log(OpNode):
    """Logical formula: op is '&', '|' or 'not' (b None)."""
    __slots__ = ()


class PlanTerm(Term):
    """A plan (or plan body) written as a term, `{ @l +!g <- a }`, for .add_plan / .relevant_plans."""
    __slots__ = ("plan", "body", "trigger")

    def __init__(self, plan=None, body=None, trigger=None) -> None:
        self.plan = plan
        self.body = body
        self.trigger = trigger

    def __eq__(self, other) -> bool:
        return (type(other) is PlanTerm and other.plan is self.plan and other.body == self.body
                and other.trigger == self.trigger)

    def __hash__(self) -> int:
        return id(self.plan) ^ hash(str(self))

    def __repr__(self) -> str:
        if self.plan is not None:
            return "{ " + self.plan.text() + " }"
        if self.trigger is not None:
            return "{ " + str(self.trigger) + " }"
        return "{ " + "; ".join(str(s) for s in (self.body or ())) + " }"

    __str__ = __repr__


class ObjTerm(Term):
    """Holds a Python object (a unifier backup for while/for), never printed in programs."""
    __slots__ = ("obj",)

    def __init__(self, obj) -> None:
        self.obj = obj

    def __repr__(self) -> str:
        return "<object>"


TRUE = Struct("true")
FALSE = Struct("false")
SELF = Struct("self")
PERCEPT = Struct("percept")
SOURCE_SELF = Struct("source", (SELF,))
SOURCE_PERCEPT = Struct("source", (PERCEPT,))


def source(name: str) -> Struct:
    if name == "self":
        return SOURCE_SELF
    if name == "percept":
        return SOURCE_PERCEPT
    return Struct("source", (Struct(name),))


def atom(name: str) -> Struct:
    return Struct(name)


DEFAULT_NS = Struct("default")


def ns_term(ns: Optional[Term]) -> Term:
    """The namespace as a term: the atom `default` for the default one (None)."""
    return DEFAULT_NS if ns is None else ns


# ---------------------------------------------------------------------------------------------
# printing (Jason's toString: no spaces, integral doubles without ".0", Java Double.toString)

def _java_sci(v: float) -> str:
    r = repr(v)
    neg = r.startswith("-")
    if neg:
        r = r[1:]
    if "e" in r:
        mant, exp = r.split("e")
        exp = int(exp)
    else:
        mant, exp = r, 0
    if "." in mant:
        ip, fp = mant.split(".")
    else:
        ip, fp = mant, ""
    digits = (ip + fp).lstrip("0")
    point = len(ip) + exp  # decimal point position relative to the start of ip+fp
    lead_zeros = len(ip + fp) - len((ip + fp).lstrip("0"))
    point -= lead_zeros
    digits = digits.rstrip("0") or "0"
    e = point - 1
    frac = digits[1:] or "0"
    return ("-" if neg else "") + digits[0] + "." + frac + "E" + str(e)


def num_str(v: float) -> str:
    if v != v:
        return "NaN"
    if v in (math.inf, -math.inf):
        return "Infinity" if v > 0 else "-Infinity"
    if abs(v) < 9.2e18 and v == int(v):
        return str(int(v))
    a = abs(v)
    if 1e-3 <= a < 1e7:
        return repr(v)
    return _java_sci(v)


def term_str(t: Term) -> str:
    out = []
    _write(t, out)
    return "".join(out)


def _write(t: Term, out: list) -> None:
    tt = type(t)
    if tt is Struct:
        if t.ns is not None:
            _write(t.ns, out)
            out.append("::")
        if t.neg:
            out.append("~")
        out.append(t.functor)
        if t.args:
            out.append("(")
            first = True
            for a in t.args:
                if not first:
                    out.append(",")
                first = False
                _write(a, out)
            out.append(")")
        if t.annots:
            out.append("[")
            first = True
            for a in t.annots:
                if type(a) is AnnTail:
                    out.append("|" + a.name)
                    break
                if not first:
                    out.append(",")
                first = False
                _write(a, out)
            out.append("]")
    elif tt is Cons:
        out.append("[")
        first = True
        while type(t) is Cons:
            if not first:
                out.append(",")
            first = False
            _write(t.head, out)
            t = t.tail
        if t is not NIL:
            out.append("|")
            _write(t, out)
        out.append("]")
    elif tt is AnnVar:
        out.append(t.name)
        out.append("[")
        for k, a in enumerate(t.annots):
            if k:
                out.append(",")
            _write(a, out)
        out.append("]")
    elif tt is Arith and t.op == "func0":
        out.append(t.a.functor)
    elif tt is Arith:
        out.append("(")
        if t.b is None:
            out.append(t.op)
            _write(t.a, out)
        else:
            _write(t.a, out)
            out.append(" " + t.op + " " if t.op[0].isalpha() else t.op)
            _write(t.b, out)
        out.append(")")
    elif tt is Rel:
        out.append("(")
        _write(t.a, out)
        out.append(t.op)
        _write(t.b, out)
        out.append(")")
    elif tt is Log:
        if t.op == "not":
            out.append("not (")
            _write(t.a, out)
            out.append(")")
        else:
            out.append("(")
            _write(t.a, out)
            out.append(" " + t.op + " ")
            _write(t.b, out)
            out.append(")")
    else:
        out.append(repr(t))


# ---------------------------------------------------------------------------------------------
# standard order (Jason compareTo): numbers < strings < lists < literals (functor, ~, args, annots)

def _rank(t: Term) -> int:
    tt = type(t)
    if tt is Var:
        return 0
    if tt is Num:
        return 1
    if tt is Str:
        return 2
    if tt is Cons or t is NIL:
        return 3
    # an annotation tail (`p[a|T]`) sorts after every annotation, so merges keep it last
    return 4 if tt is not AnnTail else 9


def compare(a: Term, b: Term) -> int:
    ra, rb = _rank(a), _rank(b)
    if ra != rb:
        return -1 if ra < rb else 1
    ta = type(a)
    if ta is Num:
        return (a.val > b.val) - (a.val < b.val)
    if ta is Str:
        return (a.val > b.val) - (a.val < b.val)
    if ta is Var:
        return (a.name > b.name) - (a.name < b.name)
    if ra == 3:
        while type(a) is Cons and type(b) is Cons:
            c = compare(a.head, b.head)
            if c:
                return c
            a, b = a.tail, b.tail
        if a is NIL and b is NIL:
            return 0
        if a is NIL:
            return -1
        if b is NIL:
            return 1
        return compare(a, b)
    if ta is Struct and type(b) is Struct:
        if a.ns != b.ns:
            # Jason's Atom.compareTo: the namespaces first (`default` against the other's name)
            return compare(ns_term(a.ns), ns_term(b.ns))
        if a.functor != b.functor:
            return -1 if a.functor < b.functor else 1
        if a.neg != b.neg:
            return 1 if a.neg else -1
        for x, y in zip(a.args, b.args):
            c = compare(x, y)
            if c:
                return c
        if len(a.args) != len(b.args):
            return -1 if len(a.args) < len(b.args) else 1
        for x, y in zip(a.annots, b.annots):
            c = compare(x, y)
            if c:
                return c
        return (len(a.annots) > len(b.annots)) - (len(a.annots) < len(b.annots))
    sa, sb = str(a), str(b)
    return (sa > sb) - (sa < sb)


def merge_annots(existing: Tuple[Term, ...], extra: Iterable[Term]) -> Tuple[Term, ...]:
    """Sorted set union, as Jason's addAnnot keeps annotations."""
    out = list(existing)
    for x in extra:
        lo, hi = 0, len(out)
        while lo < hi:
            mid = (lo + hi) // 2
            c = compare(out[mid], x)
            if c < 0:
                lo = mid + 1
            elif c > 0:
                hi = mid
            else:
                lo = -1
                break
        if lo >= 0:
            out.insert(lo, x)
    return tuple(out)
