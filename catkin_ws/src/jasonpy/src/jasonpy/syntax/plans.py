"""Plans, triggers, rules and plan-body steps: the program structure the parser builds."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional, Tuple

from .terms import TRUE, Struct, Term, term_str

# body step kinds
ACTION, INTERNAL, ACHIEVE, ACHIEVE_NF, TEST, ADD_BEL, ADD_BEL_BEGIN, ADD_BEL_END, ADD_BEL_NF, \
    DEL_BEL, DEL_BEL_NF, DEL_ADD_BEL, CONSTRAINT, IF, WHILE, FOR, VAR_STEP = range(17)

_PREFIX = {ACTION: "", INTERNAL: "", ACHIEVE: "!", ACHIEVE_NF: "!!", TEST: "?", ADD_BEL: "+",
           ADD_BEL_BEGIN: "+<", ADD_BEL_END: "+>", ADD_BEL_NF: "++", DEL_BEL: "-", DEL_BEL_NF: "--",
           DEL_ADD_BEL: "-+", CONSTRAINT: "", VAR_STEP: ""}

ADD, DEL = "+", "-"
# the label of `@[atomic] +!g`: the plan library names it (p__N) when it adds the plan
AUTO_LABEL = ""
ACHIEVE_T, TEST_T, BELIEF_T = "!", "?", ""


class Trigger:
    """`+!g`, `-?g`, `+b` ...: op is '+' or '-', kind is '!', '?' or '' (belief)."""
    __slots__ = ("op", "kind", "lit")

    def __init__(self, op: str, kind: str, lit: Term) -> None:
        self.op = op
        self.kind = kind
        self.lit = lit

    @property
    def is_goal(self) -> bool:
        return self.kind != ""

    @property
    def is_achieve(self) -> bool:
        return self.kind == "!"

    @property
    def is_addition(self) -> bool:
        return self.op == "+"

    def key(self):
        lit = self.lit
        if type(lit) is Struct:
            return (self.op, self.kind, lit.functor, len(lit.args), lit.neg)
        return (self.op, self.kind, None)

    def __eq__(self, other) -> bool:
        return (isinstance(other, Trigger) and other.op == self.op and other.kind == self.kind
                and other.lit == self.lit)

    def __hash__(self) -> int:
        return hash((self.op, self.kind, self.lit))

    def __repr__(self) -> str:
        return self.op + self.kind + term_str(self.lit)

    __str__ = __repr__


class BodyStep:
    __slots__ = ("kind", "term", "extra", "line")

    def __init__(self, kind: int, term: Term, extra=None, line: int = 0) -> None:
        self.kind = kind
        self.term = term
        self.extra = extra  # IF: (then, else); WHILE/FOR: (body,) ; runtime state for loops
        self.line = line

    def __repr__(self) -> str:
        if self.kind == IF:
            cond = self.term
            then, els = self.extra
            s = "if (" + term_str(cond) + ") {" + "; ".join(map(str, then)) + "}"
            if els is not None:
                s += " else {" + "; ".join(map(str, els)) + "}"
            return s
        if self.kind in (WHILE, FOR):
            kw = "while" if self.kind == WHILE else "for"
            return kw + " (" + term_str(self.term) + ") {" + "; ".join(map(str, self.extra[0])) + "}"
        return _PREFIX[self.kind] + term_str(self.term)

    __str__ = __repr__

    def __eq__(self, other) -> bool:
        return isinstance(other, BodyStep) and other.kind == self.kind and other.term == self.term

    def __hash__(self) -> int:
        return hash((self.kind, self.term))


class Plan:
    __slots__ = ("label", "trigger", "context", "body", "atomic", "source", "line", "src_line", "file")

    def __init__(self, label: Optional[Struct], trigger: Trigger, context: Optional[Term],
                 body: Tuple[BodyStep, ...], source: str = "self", line: int = 0,
                 src_line: Optional[int] = None, file: str = "") -> None:
        # line: where the plan starts; src_line: Jason's code_line for it (the label's line, or
        # else the line of the first `:`, `<-` or `.` after the trigger)
        self.src_line = line if src_line is None else src_line
        self.label = label
        self.trigger = trigger
        self.context = context
        self.body = body
        self.source = source
        self.line = line
        self.file = file      # where it was written (an {include}d file's own name), "" when not parsed
        self.atomic = bool(label is not None and any(
            type(a) is Struct and a.functor == "atomic" and not a.args for a in label.annots))

    def __repr__(self) -> str:
        return self.text() + "."

    def text(self) -> str:
        """As Jason prints it, without the final `.` (a plan term adds braces instead)."""
        s = ""
        if self.label is not None:
            s = "@" + term_str(self.label) + " "
        s += str(self.trigger)
        if self.context is not None and self.context != TRUE:
            s += " : " + term_str(self.context)
        if self.body:
            s += " <- " + "; ".join(map(str, self.body))
        return s

    __str__ = __repr__


@dataclass(frozen=True)
class Rule:
    head: Struct
    body: Term

    def __str__(self) -> str:
        return term_str(self.head) + " :- " + term_str(self.body)


@dataclass
class Program:
    """A parsed .asl: beliefs/rules and goals in source order, plans in source order."""
    beliefs: List = field(default_factory=list)
    goals: List[Struct] = field(default_factory=list)
    plans: List[Plan] = field(default_factory=list)
