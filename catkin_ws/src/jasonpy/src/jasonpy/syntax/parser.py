"""Hand-written recursive-descent parser for Jason 3.x AgentSpeak (programs, plans, terms, literals)."""
from __future__ import annotations

import itertools
import logging
import re
from pathlib import Path
from typing import List, Optional, Tuple

from .lexer import AslSyntaxError, Token, error_at, tokenize
from .plans import (AUTO_LABEL, ACHIEVE, ACHIEVE_NF, ACTION, ADD_BEL, ADD_BEL_BEGIN, ADD_BEL_END, ADD_BEL_NF,
                    BodyStep, CONSTRAINT, DEL_ADD_BEL, DEL_BEL, DEL_BEL_NF, FOR, IF, INTERNAL, Plan,
                    Program, Rule, TEST, Trigger, VAR_STEP, WHILE)
from .terms import (AnnTail, AnnVar, Arith, Cons, Log, NIL, Num, PlanTerm, Rel, Str, Struct, Term, Var, merge_annots)

_anon = itertools.count(1)
log = logging.getLogger("jasonpy")
_REL_OPS = ("==", "\\==", "=..", "=", "<=", ">=", "<", ">")
_KEYWORDS_EXPR = {"div", "mod", "not"}
_KEYWORDS_STATEMENT = {"if", "elif", "else", "for", "while"}
# A name written as a bare atom (Jason's ATOM token without dots or quotes), and the words the
# grammar keeps for itself, which do not read back as plain atoms everywhere.
PLAIN_NAME = r"[a-z][A-Za-z0-9_]*"
KEYWORDS = frozenset({"not", "div", "mod", "if", "elif", "else", "for", "while", "true", "false", "begin", "end"})
# the paper (and much of the literature) typesets the connectives as words; Jason does not read them
_TYPESET_CONNECTIVES = {"and": "&", "or": "|"}


# Jason's ASSyntax keywords (name, arity): always in the default namespace, even inside a module
_NS_KEYWORDS = frozenset({("atomic", 0), ("breakpoint", 0), ("all_unifs", 0), ("default", 0), ("this_ns", 0),
                          ("source", 1), ("self", 0), ("percept", 0), ("tell", 0), ("untell", 0),
                          ("achieve", 0), ("unachieve", 0), ("askOne", 0), ("askAll", 0), ("askHow", 0),
                          ("tellHow", 0), ("untellHow", 0), ("true", 0), ("false", 0)})
# a local namespace's name (NameSpace.LOCAL_PREFIX): no program text can name it, no variable takes it
LOCAL_PREFIX = "#"


class Parser:
    def __init__(self, text: str, file: str = "<text>", ns_counter: Optional[List[int]] = None) -> None:
        self.text = text
        self.file = file
        self.toks = tokenize(text, file)
        self.i = 0
        # Jason's as2j `namespace` (where a literal goes when none is written; the default one
        # inside arguments, annotations and lists) and `thisnamespace` (the module's, for `::b`)
        self.ns: Optional[Term] = None
        self.this_ns: Optional[Term] = None
        self.ns_stack: List[Optional[Term]] = []
        self.local_ns: dict = {}
        # local namespaces are numbered per program (Jason counts per JVM; a trace is one agent's)
        self.ns_counter = ns_counter if ns_counter is not None else [0]

    # -- token helpers --------------------------------------------------------------------------
    def peek(self, k: int = 0) -> Token:
        return self.toks[min(self.i + k, len(self.toks) - 1)]

    def next(self) -> Token:
        t = self.toks[self.i]
        if self.i < len(self.toks) - 1:
            self.i += 1
        return t

    def is_op(self, text: str, k: int = 0) -> bool:
        t = self.peek(k)
        return t.kind == "op" and t.text == text

    def glued(self, k: int = 0) -> bool:
        """Token k+1 starts exactly where token k ends (for `+<`, `-+`, `++`, `--`)."""
        return self.peek(k).end == self.peek(k + 1).pos

    def expect(self, text: str) -> Token:
        t = self.peek()
        if t.kind == "op" and t.text == text:
            return self.next()
        raise self.err(t, f"expected '{text}' but found {self.describe(t)}{self.typeset_hint(t)}")

    def typeset_hint(self, t: Token) -> str:
        sym = _TYPESET_CONNECTIVES.get(t.text) if t.kind == "atom" else None
        return f" (AgentSpeak writes the connective '{t.text}' as '{sym}')" if sym else ""

    def describe(self, t: Token) -> str:
        return "end of input" if t.kind == "eof" else f"'{t.text}'"

    def err(self, t: Token, msg: str) -> AslSyntaxError:
        return error_at(self.text, t.pos, msg, self.file)

    def set_ns(self, ns: Optional[Term]) -> None:
        self.ns = self.this_ns = ns

    def map_ns(self, ns: Optional[Term]) -> Optional[Term]:
        """A namespace declared local in this file is its unique name (`priv` is `#1priv`)."""
        if type(ns) is Struct:
            return self.local_ns.get(ns.functor, ns)
        return ns

    def line_of(self, t: Token) -> int:
        return self.text.count("\n", 0, t.pos) + 1

    # -- program --------------------------------------------------------------------------------
    def program(self, prog: Optional[Program] = None) -> Program:
        prog = prog or Program()
        while self.peek().kind != "eof" or self.ns_stack:
            if self.peek().kind == "eof":
                raise self.err(self.peek(), "'{ end }' expected: a '{ begin namespace(...) }' is not closed")
            t = self.peek()
            if self.is_op("{"):
                self.directive(prog)
            elif self.is_op("!"):
                self.next()
                if self.is_op("!"):
                    raise self.err(self.peek(), "Encountered \"!!\": initial goals use a single '!'")
                g = self.literal()
                self.expect(".")
                prog.goals.append(g)
            elif self.is_op("@") or self.is_op("+") or self.is_op("-") or self.is_op("^"):
                prog.plans.append(self.plan())
                self.expect(".")
            elif t.kind in ("atom", "var") or self.is_op("~") or self.is_op("::"):
                head = self.literal()
                if self.is_op(":-"):
                    self.next()
                    body = self.log_expr()
                    self.expect(".")
                    prog.beliefs.append(Rule(head, body))
                else:
                    self.expect(".")
                    if type(head) is not Struct:
                        raise self.err(t, "a belief must be a literal")
                    prog.beliefs.append(head)
            else:
                raise self.err(t, f"unexpected {self.describe(t)}: expected a belief, rule, goal or plan")
        return prog

    def directive(self, prog: Program) -> None:
        start = self.expect("{")
        name = self.next()
        if name.kind != "atom":
            raise self.err(name, "expected a directive name")
        if name.text == "begin" and self.peek().text != "namespace":
            # ignoring them would load the plans inside without the goal pattern's extra plans
            raise self.err(name, f"directive '{name.text}' is not supported: jasonpy has no directive "
                                 f"blocks (goal patterns)")
        if name.text == "end":
            self.expect("}")
            if not self.ns_stack:
                raise self.err(name, "'{ end }' without a '{ begin ... }' before it")
            self.set_ns(self.ns_stack.pop())
            return
        block = name.text == "begin"
        if block:
            name = self.next()
        args = []
        outer, self.ns = self.ns, None  # a directive's arguments are terms of the default namespace
        if self.is_op("("):
            self.next()
            args.append(self.term())
            while self.is_op(","):
                self.next()
                args.append(self.term())
            self.expect(")")
        self.ns = outer
        self.expect("}")
        if name.text == "namespace":
            self.begin_namespace(name, args)
            if not block:  # `{ namespace(ns, local) }` only declares it
                self.set_ns(self.ns_stack.pop())
            return
        if name.text == "include":
            if not args or type(args[0]) is not Str:
                raise self.err(name, "include needs a file name string")
            base = Path(self.file).parent if self.file != "<text>" else Path(".")
            path = base / args[0].val
            try:
                text = path.read_text()
            except OSError as e:
                raise self.err(start, f"cannot include {path}: {e.strerror}")
            inc = Parser(text, str(path), self.ns_counter)
            inc.set_ns(self.ns)
            inc.program(prog)
        else:
            raise self.err(name, f"unknown directive '{name.text}'")

    def begin_namespace(self, name: Token, args: List[Term]) -> None:
        """`{ begin namespace(NS) }`, `namespace(NS, local|global)`: what follows, up to `{ end }`,
        goes into NS unless it names another. A bad argument is logged (file:line:column) and
        leaves the namespace as it was, as Jason's NameSpace.begin does: Jason accepts the program."""
        self.ns_stack.append(self.ns)
        ns = args[0] if args else None
        if type(ns) is not Struct or ns.args or ns.annots or ns.neg or ns.ns is not None:
            self.warn(name, f"the first parameter of the directive namespace should be an atom and not {ns}")
            return
        new: Optional[Term] = None if ns.functor == "default" else Struct(ns.functor)
        if len(args) > 1:
            kind = args[1]
            if type(kind) is not Struct or kind.args or kind.functor not in ("local", "global"):
                self.warn(name, "the second parameter of the directive namespace should be either local or global")
                return
            if kind.functor == "global":
                self.local_ns.pop(ns.functor, None)
            elif new is not None:
                if ns.functor not in self.local_ns:
                    self.ns_counter[0] += 1
                    self.local_ns[ns.functor] = Struct(f"{LOCAL_PREFIX}{self.ns_counter[0]}{ns.functor}")
                new = self.local_ns[ns.functor]
        self.set_ns(new)

    def warn(self, t: Token, msg: str) -> None:
        e = error_at(self.text, t.pos, msg, self.file)
        log.warning("%s:%d:%d: %s", e.file, e.line, e.column, msg)

    # -- plans ----------------------------------------------------------------------------------
    def plan(self) -> Plan:
        first = self.peek()
        label = None
        if self.is_op("@"):
            self.next()
            label = self.plan_label()
        trig = self.trigger()
        src_line = self.line_of(first) if label is not None else self.line_of(self.peek())
        ctx = None
        if self.is_op(":"):
            self.next()
            ctx = self.log_expr()
        body: Tuple[BodyStep, ...] = ()
        if self.is_op("<-"):
            arrow = self.next()
            if self.is_op(".") or self.is_op("}"):
                raise self.err(arrow, "a plan body is expected after '<-'")
            body = tuple(self.body(terminators=(".", "}")))
        return Plan(label, trig, ctx, body, line=self.line_of(first), src_line=src_line, file=self.file)

    def plan_label(self) -> Struct:
        """After `@`: an atom in the block's namespace (Jason's plan_annotation: `new Pred(namespace,
        name)`), with annotations or not; `@[atomic]` alone is a plan whose label is made when it
        is added (AUTO_LABEL). Nothing else: `@ns::l`, `@l(1)` and `@L` are Jason syntax errors."""
        t = self.peek()
        if self.is_op("["):
            name, ns = AUTO_LABEL, None
        elif t.kind in ("atom", "ia"):
            self.next()
            name, ns = t.text, self.ns
        else:
            raise self.err(t, f"a plan label must be an atom, not {self.describe(t)}")
        outer, self.ns = self.ns, None  # annotations are terms of the default namespace
        annots = self.annotations() if self.is_op("[") else ()
        self.ns = outer
        return Struct(name, (), annots, False, ns)

    def trigger(self) -> Trigger:
        t = self.next()
        if t.kind != "op" or t.text not in "+-^":
            raise self.err(t, f"expected a triggering event but found {self.describe(t)}")
        kind = ""
        if self.is_op("!"):
            self.next()
            kind = "!"
        elif self.is_op("?"):
            self.next()
            kind = "?"
        lit = self.literal()
        return Trigger(t.text, kind, lit)

    def body(self, terminators) -> List[BodyStep]:
        steps: List[BodyStep] = []
        if self.peek().kind == "op" and self.peek().text in terminators:
            return steps
        while True:
            step, block = self.body_formula()
            steps.append(step)
            if self.is_op(";"):
                self.next()
                if self.peek().kind == "op" and self.peek().text in terminators:
                    return steps
                continue
            if block and not (self.peek().kind == "op" and self.peek().text in terminators):
                continue
            return steps

    def block(self) -> List[BodyStep]:
        self.expect("{")
        steps = self.body(terminators=("}",))
        self.expect("}")
        return steps

    def body_formula(self) -> Tuple[BodyStep, bool]:
        t = self.peek()
        line = self.line_of(t)
        if t.kind == "atom" and t.text in ("if", "while", "for") and self.is_op("(", 1):
            self.next()
            self.expect("(")
            cond = self.log_expr()
            self.expect(")")
            then = self.block()
            if t.text == "while":
                return BodyStep(WHILE, cond, (tuple(then),), line), True
            if t.text == "for":
                return BodyStep(FOR, cond, (tuple(then),), line), True
            return BodyStep(IF, cond, (tuple(then), self.else_part()), line), True
        if t.kind == "op":
            op = t.text
            if op == "!!":
                self.next()
                return BodyStep(ACHIEVE_NF, self.literal(), None, line), False
            if op == "!":
                self.next()
                return BodyStep(ACHIEVE, self.literal(), None, line), False
            if op == "?":
                self.next()
                return BodyStep(TEST, self.log_expr(), None, line), False
            if op in "+-" and self.peek(1).kind == "op" and self.glued():
                nxt = self.peek(1).text
                kinds = {("+", "<"): ADD_BEL_BEGIN, ("+", ">"): ADD_BEL_END, ("+", "+"): ADD_BEL_NF,
                         ("-", "-"): DEL_BEL_NF, ("-", "+"): DEL_ADD_BEL}
                k = kinds.get((op, nxt))
                if k is not None:
                    self.next()
                    self.next()
                    return BodyStep(k, self.literal(), None, line), False
            if op == "+":
                self.next()
                return BodyStep(ADD_BEL, self.literal(), None, line), False
            if op == "-":
                self.next()
                return BodyStep(DEL_BEL, self.literal(), None, line), False
        f = self.log_expr()
        if type(f) is Struct:
            if f.functor.startswith("."):
                return BodyStep(INTERNAL, f, None, line), False
            return BodyStep(ACTION, f, None, line), False
        if type(f) is Var:
            return BodyStep(VAR_STEP, f, None, line), False
        if type(f) in (Rel, Log):
            return BodyStep(CONSTRAINT, f, None, line), False
        if type(f) is Cons or f is NIL or type(f) is PlanTerm:
            # Jason runs a list or a plan term written as a step as an action ({a} as a)
            if type(f) is PlanTerm and f.body is not None and len(f.body) == 1 \
                    and f.body[0].kind == ACTION:
                f = f.body[0].term
            return BodyStep(ACTION, f, None, line), False
        raise self.err(t, f"'{f}' cannot be a plan body formula")

    def else_part(self):
        t = self.peek()
        if t.kind == "atom" and t.text == "elif" and self.is_op("(", 1):
            line = self.line_of(t)
            self.next()
            self.expect("(")
            cond = self.log_expr()
            self.expect(")")
            then = self.block()
            return (BodyStep(IF, cond, (tuple(then), self.else_part()), line),)
        if t.kind == "atom" and t.text == "else":
            self.next()
            return tuple(self.block())
        return None

    # -- formulas and terms ---------------------------------------------------------------------
    def log_expr(self) -> Term:
        a = self.and_expr()
        while self.is_op("|"):
            self.next()
            a = Log("|", a, self.and_expr())
        return a

    def and_expr(self) -> Term:
        a = self.not_expr()
        while self.is_op("&"):
            self.next()
            a = Log("&", a, self.not_expr())
        return a

    def not_expr(self) -> Term:
        t = self.peek()
        if t.kind == "atom" and t.text == "not":
            nxt = self.peek(1)
            if not (nxt.kind == "op" and nxt.text in (")", ",", ".", ";", "]", "&", "|", ":-", "<-")):
                self.next()
                if self.peek().kind == "atom" and self.peek().text == "not":
                    raise self.err(self.peek(), "unexpected 'not' after 'not' (write not (not F))")
                return Log("not", self.not_expr(), None)
        return self.rel_expr()

    def rel_expr(self) -> Term:
        a = self.arith()
        t = self.peek()
        if t.kind == "op" and t.text in _REL_OPS:
            self.next()
            b = self.arith()
            if self.ns is not None:
                # the operands are terms, not literals: the module's own namespace goes (Jason's rel_expr)
                a, b = self.out_of_module(a), self.out_of_module(b)
            return Rel(t.text, a, b)
        return a

    def out_of_module(self, t: Term) -> Term:
        if type(t) is Struct and t.ns is not None and t.ns == self.ns:
            return t.with_ns(None)
        if type(t) is Var and t.ns is not None and t.ns == self.ns:
            return Var(t.name)
        return t

    def arith(self) -> Term:
        a = self.mul()
        while True:
            t = self.peek()
            if t.kind == "op" and t.text in "+-" and not (self.peek(1).kind == "op" and self.glued()
                                                          and (t.text, self.peek(1).text) in (("-", "+"), ("+", "<"), ("+", ">"))):
                self.next()
                a = self.arith_op(t, a, self.mul())
            else:
                return a

    def mul(self) -> Term:
        a = self.power()
        while True:
            t = self.peek()
            if (t.kind == "op" and t.text in ("*", "/")) or (t.kind == "atom" and t.text in ("div", "mod")):
                self.next()
                a = self.arith_op(t, a, self.power())
            else:
                return a

    def power(self) -> Term:
        a = self.unary()
        if self.is_op("**"):
            t = self.next()
            return self.arith_op(t, a, self.power())
        return a

    def unary(self) -> Term:
        if self.is_op("-"):
            op = self.next()
            if self.peek().kind == "num":
                # Jason keeps (-1) as an expression until it is evaluated, which every use of it
                # does (unification, arithmetic, actions, messages): folding it gives the same terms
                return Num(-float(self.next().text))
            arg = self.peek()
            return Arith("-", self.numeric(op, arg, self.unary()), None)
        if self.is_op("+"):
            op = self.next()
            arg = self.peek()
            return self.numeric(op, arg, self.unary())
        return self.primary()

    def arith_op(self, op: Token, a: Term, b: Term) -> Term:
        return Arith(op.text, self.numeric(op, op, a), self.numeric(op, op, b))

    def numeric(self, op: Token, where: Token, t: Term) -> Term:
        """`t` as an operand of `op`; Jason refuses anything that cannot evaluate to a number (`-x`)."""
        if type(t) in (Num, Var, Arith) or (type(t) is Struct and "." in t.functor):
            return t
        raise self.err(where, f"the argument '{t}' of operator '{op.text}' is not numeric or variable")

    def primary(self) -> Term:
        t = self.peek()
        if t.kind == "num":
            self.next()
            return Num(float(t.text))
        if t.kind == "str":
            self.next()
            return Str(t.text)
        if self.is_op("("):
            self.next()
            e = self.log_expr()
            self.expect(")")
            return e
        if self.is_op("["):
            return self.list_term()
        if self.is_op("{"):
            return self.plan_term()
        if t.kind in ("atom", "var", "ia") or self.is_op("~") or self.is_op("::"):
            return self.literal()
        raise self.err(t, f"unexpected {self.describe(t)}")

    def list_term(self) -> Term:
        outer, self.ns = self.ns, None  # list items are terms of the default namespace
        try:
            return self.list_items()
        finally:
            self.ns = outer

    def list_items(self) -> Term:
        self.expect("[")
        if self.is_op("]"):
            self.next()
            return NIL
        items = [self.and_expr()]
        while self.is_op(","):
            self.next()
            items.append(self.and_expr())
        tail: Term = NIL
        if self.is_op("|"):
            self.next()
            where = self.peek()
            tail = self.and_expr()
            if type(tail) is not Var and type(tail) is not Cons and tail is not NIL:
                raise self.err(where, f"the tail of a list must be a list or a variable, not '{tail}'")
        self.expect("]")
        out = tail
        for x in reversed(items):
            out = Cons(x, out)
        return out

    def plan_term(self) -> Term:
        self.expect("{")
        if self.is_op("@") or self.is_op("^") or ((self.is_op("+") or self.is_op("-")) and
                               not (self.peek(1).kind == "op" and self.glued()
                                    and self.peek(1).text in "<>+-")):
            if self.is_op("@"):
                p = self.plan()
                self.expect("}")
                return PlanTerm(plan=p)
            save = self.i
            trig = self.trigger()
            if self.is_op("}"):
                self.next()
                return PlanTerm(trigger=trig)
            self.i = save
            p = self.plan()
            self.expect("}")
            return PlanTerm(plan=p)
        steps = self.body(terminators=("}",))
        self.expect("}")
        return PlanTerm(body=tuple(steps))

    def term(self) -> Term:
        t = self.log_expr()
        if type(t) is Struct and t.functor == "this_ns" and not t.args and not t.annots and not t.neg:
            # Jason's changeToAtom: the atom this_ns as a term is the module's namespace
            return self.this_ns if self.this_ns is not None else Struct("default")
        return t

    def annotations(self) -> Tuple[Term, ...]:
        """`[a, b(X)]` after a literal or a variable (sorted, duplicates merged)."""
        self.next()
        annots: Tuple[Term, ...] = ()
        al = []
        if not self.is_op("]") and not self.is_op("|"):
            al.append(self.and_expr())
            while self.is_op(","):
                self.next()
                al.append(self.and_expr())
        if self.is_op("|"):
            self.next()
            if self.is_op("["):
                # Jason's grammar takes a list as the tail too: `p[a|[b|T]]` is `p[a,b|T]`
                t = self.and_expr()
                while type(t) is Cons:
                    al.append(t.head)
                    t = t.tail
                if type(t) is Var:
                    al.append(AnnTail(t.name))
            else:
                t = self.next()
                if t.kind != "var":
                    raise self.err(t, f"the tail of annotations must be a variable or a list, not "
                                      f"{self.describe(t)}")
                al.append(AnnTail(f"_{next(_anon)}" if t.text == "_" else t.text))
        if al:
            annots = merge_annots((), al)
        self.expect("]")
        return annots

    def namespace_prefix(self):
        """The namespace of the literal that follows: the one written before it (`ns::`, `NS::`,
        `default::`, `this_ns::`, `::` for the module's own), else the parser's current one."""
        t = self.peek()
        if t.kind == "op" and t.text == "::":
            self.next()
            return self.this_ns
        if t.kind in ("atom", "var") and self.is_op("::", 1):
            self.next()
            self.next()
            if t.kind == "var":
                return Var(f"_{next(_anon)}") if t.text == "_" else Var(t.text)
            if t.text == "default":
                return None
            if t.text == "this_ns":
                return self.this_ns
            return Struct(t.text)
        if t.kind == "var" and self.is_op("[", 1):
            # `X[a]::b`: look past the annotations for the separator
            depth, k = 0, 1
            while True:
                tk = self.peek(k)
                if tk.kind == "eof":
                    break
                if tk.kind == "op" and tk.text == "[":
                    depth += 1
                elif tk.kind == "op" and tk.text == "]":
                    depth -= 1
                    if depth == 0:
                        if self.is_op("::", k + 1):
                            raise self.err(t, "a namespace cannot have annotations")
                        break
                k += 1
        return self.ns

    def literal(self) -> Term:
        toks, i = self.toks, self.i
        t0 = toks[i]
        t1 = toks[i + 1] if i + 1 < len(toks) else t0
        # most literals have no namespace written: look further only when one may be
        if (t1.kind == "op" and (t1.text == "::" or (t1.text == "[" and t0.kind == "var"))) or \
                (t0.kind == "op" and t0.text == "::"):
            ns = self.namespace_prefix()
        else:
            ns = self.ns
        neg = False
        if self.is_op("~"):
            self.next()
            neg = True
        t = self.next()
        if t.kind == "var":
            if neg:
                raise self.err(t, "strong negation of a variable is not supported")
            v = Var(f"_{next(_anon)}" if t.text == "_" else t.text, ns)
            if self.is_op("["):
                outer, self.ns = self.ns, None
                annots = self.annotations()
                self.ns = outer
                return AnnVar(v.name, annots) if annots else v
            return v
        if t.kind not in ("atom", "ia"):
            raise self.err(t, f"expected a literal but found {self.describe(t)}")
        functor = t.text
        if t.kind == "atom" and functor in _KEYWORDS_EXPR and not self.is_op("("):
            raise self.err(t, f"unexpected keyword '{functor}'")
        if t.kind == "atom" and (functor in _KEYWORDS_STATEMENT or
                                 (functor in ("true", "false") and self.is_op("("))):
            # Jason's grammar has these words only as statements (or as the constants true/false)
            raise self.err(t, f"unexpected keyword '{functor}'")
        args: Tuple[Term, ...] = ()
        outer, self.ns = self.ns, None  # arguments and annotations are terms of the default namespace
        if self.is_op("("):
            self.next()
            al = [self.term()]
            while self.is_op(","):
                self.next()
                al.append(self.term())
            self.expect(")")
            args = tuple(al)
        annots: Tuple[Term, ...] = self.annotations() if self.is_op("[") else ()
        self.ns = outer
        if not args and not annots and "." in functor and not neg:
            func0 = _function_of_no_arguments(functor)
            if func0 is not None:
                return func0
        if ns is not None and (t.kind == "ia" or (functor, len(args)) in _NS_KEYWORDS):
            ns = None
        return Struct(functor, args, annots, neg, self.map_ns(ns))


def _function_of_no_arguments(name: str):
    """`math.pi`, `math.e`, `math.random`, `system.time`: evaluated wherever they stand, as in Jason."""
    from .. import stdlib  # noqa: F401  (the functions register themselves)
    from ..semantics.unifier import ARITH_FUNCS, FUNC0
    if (name, 0) in ARITH_FUNCS:
        return Arith(FUNC0, Struct(name))
    return None


def parse_program(text: str, file: str = "<text>") -> Program:
    return Parser(text, file).program()


def parse_file(path) -> Program:
    path = Path(path)
    return parse_program(path.read_text(), str(path))


def _whole(p: Parser, value):
    if p.peek().kind != "eof":
        raise p.err(p.peek(), f"unexpected {p.describe(p.peek())} after the term")
    return value


def parse_term(text: str, file: str = "<text>") -> Term:
    p = Parser(text, file)
    return _whole(p, p.term())


# Perceptions are mostly `f(a,b)` of plain atoms, read every cycle: such text is built directly (the
# full parser costs ~15 µs a literal). Keywords take the full path.
_PLAIN_LITERAL = re.compile(rf"({PLAIN_NAME})(?:\(({PLAIN_NAME}(?:,{PLAIN_NAME})*)\))?")


# Terms are immutable, so one atom object per name can be shared: the belief update then compares
# a new perception's arguments with the believed ones by identity (what a warm cache gave for free).
_ATOMS: dict = {}


def _plain_literal(text: str, _match=_PLAIN_LITERAL.fullmatch, _special=KEYWORDS,
                   _known=_ATOMS.get) -> Optional[Struct]:
    m = _match(text)
    if m is None:
        return None
    functor, args = m.groups()
    if args is None:
        return None if functor in _special else Struct(functor)
    names = args.split(",")
    if functor in _special or not _special.isdisjoint(names):
        return None
    # most percepts have one or two arguments (`line(center)`, `postPoint(post1,post2)`): built
    # without a comprehension, whose frame costs more than the rest of the tuple
    n = len(names)
    if n == 1:
        return Struct(functor, (_known(args) or _atom(args),))
    if n == 2:
        a, b = names
        return Struct(functor, (_known(a) or _atom(a), _known(b) or _atom(b)))
    return Struct(functor, tuple([_known(a) or _atom(a) for a in names]))


def _atom(name: str) -> Struct:
    a = _ATOMS.get(name)
    if a is None:
        a = Struct(name)
        if len(_ATOMS) < 10000:
            _ATOMS[name] = a
    return a


def parse_literal(text: str, file: str = "<text>") -> Struct:
    """Jason's ASSyntax.parseLiteral: one literal, nothing else."""
    plain = _plain_literal(text)
    if plain is not None:
        return plain
    p = Parser(text, file)
    lit = p.literal()
    if type(lit) is not Struct:
        raise AslSyntaxError("a literal was expected", file, 1, 1)
    return _whole(p, lit)


def parse_plan(text: str, file: str = "<text>") -> Plan:
    p = Parser(text, file)
    plan = p.plan()
    if p.is_op("."):
        p.next()
    return _whole(p, plan)
