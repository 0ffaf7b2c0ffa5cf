"""The agent and Jason's transition system: sense (BUF, mail), deliberate (SelEv, FindOp, AddIM), act."""
from __future__ import annotations

import logging
import sys
import time
from pathlib import Path
from typing import Callable, Dict, Iterable, List, Optional

from ..syntax.lexer import AslSyntaxError
from ..syntax.parser import parse_literal, parse_program
from ..syntax.plans import (ACHIEVE, ACHIEVE_NF, ACTION, ADD_BEL, ADD_BEL_BEGIN, ADD_BEL_END,
                            ADD_BEL_NF, CONSTRAINT, DEL_ADD_BEL, DEL_BEL, DEL_BEL_NF, FOR, IF,
                            INTERNAL, Plan, Program, Rule, TEST, Trigger, VAR_STEP, WHILE, BodyStep)
from ..syntax.terms import (Cons, list_items, Log, NIL, NilType, ObjTerm, PlanTerm, Rel, SOURCE_PERCEPT, SOURCE_SELF, Str,
                            Struct, Term, Var, make_list, source)
from .belief_base import BeliefBase
from .circumstance import ActionExec, Circumstance, Event, IntendedMeans, Intention, Option
from .goal_states import GoalStates, failure_reason
from .java_order import bucket, capacity
from .logic import first, solve
from .message import Message, MessageError, nested_source, parse_message
from .plan_library import PlanLibrary
from . import priorities
from .unifier import Unifier, capply, current_agent, deref, rename_vars, unify

log = logging.getLogger("jasonpy")

_KQML_FILE = Path(__file__).resolve().parent.parent / "stdlib" / "kqml_plans.asl"
_kqml_program: Optional[Program] = None
_KQML_NS = Struct("kqml")


class IAError(Exception):
    """An internal action failed with an error (fails the intention with error(ID))."""

    def __init__(self, msg: str, error: str = "internal_action", annots=()) -> None:
        super().__init__(msg)
        self.error = error
        self.annots = tuple(annots)


class SuspendIntention(Exception):
    """Raised by an internal action that parked the current intention (it is not requeued)."""


def error_annots(error_id: str, msg: str):
    return [Struct("error", (Struct(error_id),)), Struct("error_msg", (Str(msg),))]


class Settings:
    def __init__(self, tro: bool = True, accept_plans: bool = False, verbose: bool = False) -> None:
        self.tro = tro
        self.accept_plans = accept_plans
        self.verbose = verbose


class Agent:
    """A Jason agent: program, belief base, circumstance, and one reasoning cycle at a time."""

    def __init__(self, program: Optional[Program] = None, name: str = "0", arch=None,
                 accept_plans: bool = False, tro: bool = True, verbose: bool = False,
                 clock: Callable[[], float] = time.monotonic, source_file: str = "<text>") -> None:
        from ..architecture import AgentArchitecture
        from ..stdlib import REGISTRY
        # recursive rules (depth 500 and more) nest generators: give them room
        if sys.getrecursionlimit() < 20000:
            sys.setrecursionlimit(20000)
        self.name = name
        self.arch = arch if arch is not None else AgentArchitecture()
        self.arch.agent = self
        self.settings = Settings(tro, accept_plans, verbose)
        self.clock = clock
        self.source_file = source_file
        self.bb = BeliefBase()
        self.pl = PlanLibrary()
        self.priorities = priorities.PlanPriorities(self.pl)
        self.C = Circumstance()
        self.ias = REGISTRY
        self.cycle = 0
        self.mid_counter = 0
        self._ask_answers: Dict[str, List[Term]] = {}  # answers so far of an ask sent to a list
        self.timers: List = []            # (deadline, key, callback) for .wait
        self.waiters: List = []           # (condition, key, callback) for .wait(Cond)
        self._percept_cache: Dict[str, Optional[Struct]] = {}
        self._percept_capacity = 16  # of Jason's HashSet of percepts in the BB (it never shrinks)
        self._percept_threshold = 12
        self._warned_tokens = set()
        self.listeners: List[Callable[[str], None]] = []
        self._custom_option = type(self).select_option is not Agent.select_option
        if program is not None:
            self.load(program)

    # -- construction ---------------------------------------------------------------------------
    @classmethod
    def from_text(cls, text: str, name: str = "0", file: str = "<text>", **kw) -> "Agent":
        return cls(parse_program(text, file), name=name, source_file=file, **kw)

    @classmethod
    def from_file(cls, path, name: str = "0", **kw) -> "Agent":
        path = Path(path)
        return cls(parse_program(path.read_text(), str(path)), name=name, source_file=str(path), **kw)

    def load(self, program: Program) -> None:
        global _kqml_program
        if _kqml_program is None:
            _kqml_program = parse_program(_KQML_FILE.read_text(), str(_KQML_FILE))
        url = (Struct("url", (Str(Path(self.source_file).name),)),) if self.source_file != "<text>" else ()
        for p in program.plans:
            p.source = "self"
            try:
                self.pl.add(p)
            except ValueError as e:  # Jason: "There already is a plan with label ..."
                raise AslSyntaxError(str(e), self.source_file, p.line) from None
            if url:
                p.label = p.label.add_annots(url)  # Jason: url("file.asl") on a file's plans
        for p in _kqml_program.plans:
            self.pl.add(Plan(p.label, p.trigger, p.context, p.body, "kqml", p.line, p.src_line))
        for p in program.plans:
            self.plan_added(p)
        for b in reversed(program.beliefs):
            if isinstance(b, Rule):
                self.bb.add_rule(b)
            else:
                lit = b if b.has_source() else b.add_annots([SOURCE_SELF])
                self.add_bel(lit)
        self.bb.register(_KQML_NS)  # Jason's loadInitialAS: the kqml rules after the program's beliefs
        for g in program.goals:
            lit = g if g.has_source() else g.add_annots([SOURCE_SELF])
            self.C.add_event(Event(Trigger("+", "!", lit)))

    def plan_added(self, plan: Plan) -> None:
        """A `^` plan turns goal meta events on, for good (Jason's GoalListenerForMetaEvents)."""
        if plan.trigger.op == "^" and self.C.goals is None:
            self.C.watch_goals(GoalStates(self))

    # -- customisation points (Jason's Agent) ---------------------------------------------------
    # With `@label[priority(N)]` plans these select by priority (semantics/priorities.py).
    def select_event(self, events):
        if self.priorities.active:
            return priorities.select_event(self.priorities, events)
        return events.popleft() if events else None

    def select_option(self, options: List[Option]) -> Optional[Option]:
        return options[0] if options else None

    def select_intention(self, intentions):
        if self.priorities.active:
            return priorities.select_intention(self.priorities, intentions)
        return intentions.popleft() if intentions else None

    def select_message(self, mailbox):
        return mailbox.popleft() if mailbox else None

    def select_action(self, actions: List[ActionExec]) -> Optional[ActionExec]:
        return actions.pop(0) if actions else None

    def soc_acc(self, m: Message) -> bool:
        if m.ilf in ("tellHow", "untellHow", "askHow") and not self.settings.accept_plans:
            log.warning("refused %s from %s (this agent does not accept plans from others): %s",
                        m.ilf, m.sender, m)
            return False
        return True

    # -- belief update --------------------------------------------------------------------------
    def parse_percepts(self, tokens: Iterable) -> List[Struct]:
        """Literals from percept strings (cached); a token Jason rejects is dropped, warned once."""
        out = []
        cache = self._percept_cache
        for tok in tokens:
            if type(tok) is Struct:
                out.append(tok)
                continue
            lit = cache.get(tok, False)
            if lit is False:
                try:
                    lit = parse_literal(tok, "percept")
                except AslSyntaxError as e:
                    lit = None
                    if tok not in self._warned_tokens:
                        self._warned_tokens.add(tok)
                        log.warning("dropping percept %r: %s", tok, e.message)
                if len(cache) < 100000:
                    cache[tok] = lit
            if lit is not None:
                out.append(lit)
        return out

    def buf(self, percepts) -> None:
        if percepts is None:
            return
        lits = self.parse_percepts(percepts)
        new = {}
        for lit in lits:
            # lit.key() inlined and one dict operation per key: this runs for every percept of
            # every cycle, and hashing a key hashes each of its arguments in Python
            new.setdefault((lit.functor, lit.neg, lit.args) if lit.ns is None else lit.key(), lit)
        bb = self.bb
        C = self.C
        perceived = len(new)  # the size of Jason's HashSet of this cycle's percepts
        if bb.percepts:
            gone = []
            pop = new.pop
            for kb in bb.percepts.items():
                if pop(kb[0], None) is None:
                    gone.append(kb)
            if len(gone) > 1:  # in the order Jason's HashSet of percepts has them
                cap = self._percept_capacity
                gone.sort(key=lambda kb: bucket(kb[1], cap))
            for k, bel in gone:
                bb.del_annots(bel, (SOURCE_PERCEPT,))
                bb.percepts.pop(k, None)
                te = Trigger("-", "", bel)
                if self.pl.has_candidate(te):
                    # Jason rebuilds the literal from functor and terms: annotations and `~` are lost
                    te = Trigger("-", "", Struct(bel.functor, bel.args, (SOURCE_PERCEPT,)))
                    C.add_event(Event(te))
        adds = new.values()
        if len(new) > 1:  # in the order of Jason's HashSet of this cycle's percepts
            cap = capacity(perceived)
            adds = sorted(adds, key=lambda lit: bucket(lit, cap))
        for lit in adds:
            lp = lit.add_annots((SOURCE_PERCEPT,)) if lit.annots else lit.with_annots((SOURCE_PERCEPT,))
            added = bb.add(lp)
            if added:
                C.add_event(Event(Trigger("+", "", added)))
        if len(bb.percepts) > self._percept_threshold:
            self._percept_capacity = capacity(len(bb.percepts))
            self._percept_threshold = self._percept_capacity * 3 // 4

    def add_bel(self, lit: Struct) -> bool:
        if not lit.has_source():
            lit = lit.add_annots([SOURCE_SELF])
        added = self.bb.add(lit)
        if added:
            self.C.add_event(Event(Trigger("+", "", added)))
            return True
        return False

    def brf_del(self, lit: Struct, u: Unifier):
        """Jason's brf deletion: the deleted literal, or None when nothing changed."""
        bb = self.bb
        if bb.remove(lit):
            return lit
        if not lit.is_ground():
            for b in list(bb.candidates(lit)):
                if type(b) is Rule:
                    continue
                u2 = dict(u)
                if unify(lit, b, u2):
                    lit2 = capply(lit, u2)
                    rest = bb.del_annots(b, lit2.annots)
                    if rest is None:
                        u.update(u2)
                        return lit2
                    return None
        return None

    # -- the reasoning cycle --------------------------------------------------------------------
    def reasoning_cycle(self) -> None:
        current_agent[0] = self
        self.cycle += 1
        self.sense()
        self.deliberate()
        self.act()

    def sense(self) -> None:
        self.buf(self.arch.perceive())
        if self.listeners:
            for e in self.C.E:
                if e.intention is None and e.trigger.kind == "":
                    self._note("belief", e.trigger)
        for m in self.arch.check_mail() or ():
            self.C.MB.append(m)
        self.proc_msg()

    def deliberate(self) -> None:
        self._check_timers()
        C = self.C
        if C.goals is not None:
            C.goals.flush()
        while True:
            if C.AI is not None:
                return
            ev = C.AE
            C.AE = None
            if ev is not None and C.goals is not None and ev.intention is not None:
                # Jason's removeAtomicEvent tells the listeners the intention was dropped
                C.goals.dropped(ev.intention)
            if ev is None:
                if not C.E:
                    return
                ev = self.select_event(C.E)
                if ev is None:
                    return
            C.SE = ev
            if self.listeners or self.settings.verbose:
                self._note("selEv", ev)
            opt, kind = self.find_option(ev)
            if opt is not None:
                self.add_im(ev, opt)
                return
            if not self.no_plan(ev, kind):
                return

    def find_option(self, ev: Event):
        cands = self.pl.candidates(ev.trigger)
        if not cands:
            return None, "relevant"
        lit = ev.trigger.lit
        if self.priorities.active:
            cands = self.priorities.ordered(cands)
        if self._custom_option:
            opts = []
            for pl in cands:
                u = {}
                if unify(pl.trigger.lit, lit, u):
                    if pl.context is None:
                        opts.append(Option(pl, u))
                    else:
                        s = first(pl.context, self, u)
                        if s is not None:
                            opts.append(Option(pl, s))
            if not opts:
                return None, "applicable"
            return self.select_option(opts), "applicable"
        for pl in cands:
            u = {}
            if unify(pl.trigger.lit, lit, u):
                if pl.context is None:
                    return Option(pl, u), "applicable"
                for s in solve(pl.context, self, u):
                    return Option(pl, s), "applicable"
        return None, "applicable"

    def no_plan(self, ev: Event, kind: str) -> bool:
        """applyRelApplPlRule2; True when another event should be selected in this cycle."""
        t = ev.trigger
        C = self.C
        if t.op == "^":
            return True  # a meta event no plan takes is dropped
        if t.is_goal:
            msg = f"Found a goal for which there is no {kind} plan: {t}"
            if t.is_addition:
                fe = self.find_event_for_failure(ev.intention, t, on_stack=False)
                if C.goals is not None:
                    C.goals.no_plan(t, kind, fe is not None, ev.intention)
                if fe is not None:
                    fe.trigger = Trigger(fe.trigger.op, fe.trigger.kind,
                                         fe.trigger.lit.add_annots(error_annots("no_" + kind, msg)))
                    C.add_event(fe)
                    return False
                log.warning("No fail event was generated for %s", t)
                if ev.intention is not None:
                    log.warning("\n%s", ev.intention)
            log.warning(msg)
            return False
        if ev.intention is not None:
            i = ev.intention
            self.remove_action_requeue(i)
            return False
        return True

    def add_im(self, ev: Event, opt: Option) -> None:
        im = IntendedMeans(opt, Trigger(ev.trigger.op, ev.trigger.kind, capply(ev.trigger.lit, opt.unif)))
        C = self.C
        if C.goals is not None and ev.trigger.op == "+" and ev.trigger.kind == "!":
            C.goals.changed(ev.trigger.lit, "!", "executing")
        if ev.intention is None:
            i = C.new_intention()
            i.push(im)
            C.add_running(i)
            return
        i = ev.intention
        if self.settings.tro:
            top = i.peek()
            if (top is not None and top.trigger.op == "+" and im.trigger.op == "+"
                    and top.trigger.kind and im.trigger.kind and len(top.steps) == 1):
                a, b = top.trigger.lit, im.trigger.lit
                if type(a) is Struct and type(b) is Struct and a.functor == b.functor \
                        and len(a.args) == len(b.args):
                    if C.goals is not None:
                        C.goals.finished(top.trigger, "achieved")
                    i.pop()
        i.push(im)
        C.add_running(i)

    def act(self) -> None:
        C = self.C
        self.proc_act()
        si = None
        if C.AI is not None and not C.AI.suspended:
            si = C.AI
            C.AI = None
        elif C.AI is None and C.I:
            si = self.select_intention(C.I)
        C.SI = si
        if si is not None:
            if self.listeners or self.settings.verbose:
                self._note("selInt", si)
            if self.exec_int(si):
                self.clr_int(si)
        C.SI = None
        a = C.A
        if a is not None:
            C.A = None
            C.PA[a.intention.id] = a
            if C.goals is not None:
                top = a.intention.peek()
                if top is not None and top.trigger.op == "+" and top.trigger.kind:
                    C.goals.changed(top.trigger.lit, top.trigger.kind, "waiting", Struct("action", (a.term,)))
            if a.intention.atomic_count > 0:
                # Jason's atomicIntSuspended: no event and no other intention until the feedback
                C.AI = a.intention
                a.intention.suspended = True
            self.arch.act(a)

    def proc_act(self) -> None:
        C = self.C
        while C.FA:
            a = self.select_action(C.FA)
            if a is None:
                return
            i = a.intention
            if C.PA.pop(i.id, None) is None:
                continue  # the intention was dropped meanwhile: ignore its feedback
            i.suspended = False
            if a.result:
                self.remove_action_requeue(i)
                self.clr_int(i)
                if C.goals is not None:
                    why = Struct("action_executed", (a.term,))
                    for im in reversed(i.stack):
                        C.goals.changed(im.trigger.lit, im.trigger.kind, "executing", why)
            else:
                annots = error_annots("action_failed", str(a.reason or ""))
                self.generate_goal_deletion(i, annots)
                if C.AI is i:
                    C.AI = None
            return

    def action_feedback(self, action: ActionExec, success: bool, reason=None) -> None:
        """Report the outcome of an action handed to `arch.act` (now or in a later cycle)."""
        action.result = bool(success)
        action.reason = reason
        self.C.FA.append(action)

    def remove_action_requeue(self, i: Intention) -> None:
        if i.stack:
            i.peek().remove_current()
            self.C.add_running(i)

    def _go_on_if_solved(self, i: Intention, im: IntendedMeans, formula, u: Unifier) -> bool:
        """`?F` or a constraint: with a solution, bind the first one and go on; False without."""
        s = first(formula, self, u)
        if s is None:
            return False
        im.unif = s
        self.remove_action_requeue(i)
        return True

    def _belief_changed(self, sign: str, lit: Optional[Struct], i: Intention, same_focus: bool) -> None:
        """After `+b`/`-b` (same focus) or `++b`/`--b`: the event, and where the intention goes.

        With same focus the intention waits inside the event (Jason's sameFocus); with a new
        focus, or when the belief base did not change (no event), it goes on at once.
        """
        if lit is not None:
            if self.listeners or self.settings.verbose:  # the text only for someone to read it
                self._note("belief", sign + str(lit))
            self.C.add_event(Event(Trigger(sign, "", lit), i if same_focus else None))
            if same_focus:
                return
        self.remove_action_requeue(i)

    # -- ExecInt ----------------------------------------------------------------------------------
    def exec_int(self, i: Intention) -> bool:
        """Run one deed of intention i; False when ClrInt must be skipped (a subgoal was posted)."""
        if not i.stack:
            return True
        im = i.stack[-1]
        if not im.steps:
            self.remove_action_requeue(i)
            return True
        u = im.unif
        h = im.steps[-1]
        kind = h.kind
        term = h.term
        if kind == VAR_STEP:
            t = capply(term, u)
            if type(t) is not Struct:
                self.generate_goal_deletion(i, error_annots("body_var_without_value",
                                                            f"Variable '{term}' must be ground."))
                return True
            kind = INTERNAL if t.functor.startswith(".") else ACTION
            h = BodyStep(kind, t, None, h.line)
            term = t
        C = self.C
        if kind == ACTION:
            C.A = ActionExec(capply(term, u), i)
            return True
        if kind == INTERNAL:
            self.exec_ia(i, im, term, u, h)
            return True
        if kind == ACHIEVE:
            lit = self.prepare_event_literal(term, u)
            C.add_event(Event(Trigger("+", "!", lit), i))
            return False
        if kind == ACHIEVE_NF:
            lit = self.prepare_event_literal(term, u)
            C.add_event(Event(Trigger("+", "!", lit)))
            self.remove_action_requeue(i)
            return True
        if kind == TEST:
            if self._go_on_if_solved(i, im, term, u):
                return True
            if type(capply(term, u)) is Struct:
                lit = self.prepare_event_literal(term, u)
                te = Trigger("+", "?", lit)
                if self.pl.has_candidate(te):
                    C.add_event(Event(te, i))
                    return False
            self.generate_goal_deletion(i, error_annots("test_goal_failed", f"Failed to test '{term}'"))
            return True
        if kind == CONSTRAINT:
            if not self._go_on_if_solved(i, im, term, u):
                self.generate_goal_deletion(i, error_annots("constraint_failed",
                                                            f"Constraint {h} was not satisfied"))
            return True
        if kind in (ADD_BEL, ADD_BEL_BEGIN, ADD_BEL_END, ADD_BEL_NF, DEL_ADD_BEL):
            if kind == DEL_ADD_BEL:
                b2 = self.prepare_event_literal(term, u)
                anon = Struct(b2.functor, tuple(Var(f"_{n}del") for n in range(len(b2.args))),
                              b2.annots, b2.neg, b2.ns)
                anon = rename_vars(anon, {})
                dl = self.brf_del(anon, dict(u))
                if dl is not None:
                    C.add_event(Event(Trigger("-", "", dl)))
            lit = self.prepare_event_literal(term, u)
            added = self.bb.add(lit, end=(kind == ADD_BEL_END)) or None
            self._belief_changed("+", added, i, same_focus=kind != ADD_BEL_NF)
            return True
        if kind in (DEL_BEL, DEL_BEL_NF):
            t = capply(term, u)
            if type(t) in (Cons, NilType):
                # Jason: addAnnot(source(self)) of a list is logged (SEVERE) and nothing is deleted, the
                # intention goes on (an `untell [a,b]` from another agent must not stop this one)
                log.error("-%s: a list is not a literal; no belief deleted", t)
                self.remove_action_requeue(i)
                return True
            lit = self.prepare_event_literal(term, u)
            self._belief_changed("-", self.brf_del(lit, dict(u)), i, same_focus=kind == DEL_BEL)
            return True
        if kind == IF:
            then, els = h.extra
            s = first(term, self, u)
            im.remove_current()
            if s is not None:
                im.unif = s
                _insert_front(im, then)
            elif els is not None:
                _insert_front(im, els)
            C.add_running(i)
            return True
        if kind == WHILE:
            body = h.extra[0]
            backup = h.extra[1] if len(h.extra) > 1 else dict(u)
            u0 = dict(backup)
            s = first(term, self, u0)
            im.remove_current()
            if s is not None:
                im.unif = s
                _insert_front(im, tuple(body) + (BodyStep(WHILE, term, (body, backup), h.line),))
            else:
                im.unif = u0
            C.add_running(i)
            return True
        if kind == FOR:
            body = h.extra[0]
            if len(h.extra) == 1:
                sols = iter(list(solve(term, self, dict(u))))
                backup = dict(u)
            else:
                sols, backup = h.extra[1], h.extra[2]
            im.remove_current()
            nxt = next(sols, None)
            if nxt is not None:
                im.unif = nxt
                _insert_front(im, tuple(body) + (BodyStep(FOR, term, (body, sols, backup), h.line),))
            else:
                im.unif = backup
            C.add_running(i)
            return True
        raise AssertionError(kind)

    def exec_ia(self, i: Intention, im: IntendedMeans, term: Struct, u: Unifier, h: BodyStep) -> None:
        fn = self.ias.get(term.functor)
        try:
            if fn is None:
                raise IAError(f"unknown internal action '{term.functor}'", "unknown_internal_action")
            args = tuple(capply(a, u) for a in term.args)
            u2 = dict(u)
            res = fn(self, args, u2)
            if res is True:
                im.unif = u2
                ok = True
            elif res is False or res is None:
                ok = False
            else:
                s = next(iter(res), None)
                ok = s is not None
                if ok:
                    im.unif = s
            if ok:
                self.remove_action_requeue(i)
            else:
                self.generate_goal_deletion(i, error_annots("ia_failed", ""), h)
        except SuspendIntention:
            pass
        except IAError as e:
            annots = error_annots(e.error, str(e)) + list(e.annots)
            if not self.generate_goal_deletion(i, annots, h):
                log.error("%s: %s", term, e)
        except Exception as e:  # an error inside one internal action never stops the reasoner
            log.error("internal action %s raised %s: %s", term, type(e).__name__, e)
            self.generate_goal_deletion(i, error_annots("unknown", str(e)), h)

    def run_ia_in_context(self, lit: Struct, u: Unifier):
        fn = self.ias.get(lit.functor)
        if fn is None:
            log.warning("unknown internal action '%s' in a context or rule", lit.functor)
            return
        args = tuple(capply(a, u) for a in lit.args)
        u2 = dict(u)
        try:
            res = fn(self, args, u2)
        except (IAError, SuspendIntention) as e:
            log.warning("internal action %s failed in a context: %s", lit, e)
            return
        if res is True:
            yield u2
        elif res is False or res is None:
            return
        else:
            yield from res

    def prepare_event_literal(self, term: Term, u: Unifier) -> Struct:
        lit = capply(term, u)
        if type(lit) is not Struct:
            raise IAError(f"'{lit}' is not a literal", "body_var_not_literal")
        if not lit.is_ground():
            lit = rename_vars(lit, {})
        if not lit.has_source():
            lit = lit.add_annots((SOURCE_SELF,))
        return lit

    # -- ClrInt and failure -----------------------------------------------------------------------
    def clr_int(self, i: Optional[Intention]) -> None:
        C = self.C
        while i is not None:
            if not i.stack:
                C.drop_running(i)
                return
            im = i.stack[-1]
            if im.steps:
                return
            top = i.pop()
            if C.goals is not None and top.trigger.kind and top.trigger.op != "^":
                C.goals.finished(top.trigger, "achieved")
            top_lit = capply(top.trigger.lit, top.unif)
            if top.trigger.kind and top.trigger.op == "-" and i.stack:
                im = i.peek()
                if not im.steps or not _calls(im, top_lit):
                    im = i.pop()
                while i.stack and not (top.trigger.kind and _unifies(im.trigger.lit, top_lit, im.unif)
                                       and im.trigger.kind) and not _calls(im, top_lit):
                    im = i.pop()
            if i.stack:
                im = i.peek()
                if im.steps:
                    step = im.steps[-1]
                    if step.kind in (ACHIEVE, TEST) and top.trigger.op == "+":
                        _return_values(im, step, top_lit)
                    im.remove_current()

    def find_event_for_failure(self, i: Optional[Intention], tevent: Trigger, on_stack: bool = True):
        pl = self.pl
        if i is None:
            if tevent.kind and tevent.op == "+":
                ft = Trigger("-", tevent.kind, tevent.lit)
                if pl.has_candidate(ft):
                    return Event(ft, None)
            return None
        ims = list(reversed(i.stack))
        seq = ims
        if on_stack and tevent.kind and tevent.op == "-":
            idx = 0
            found = False
            im = ims[0]
            while idx + 1 < len(ims) and not found:
                idx += 1
                im = ims[idx]
                while idx + 1 < len(ims) and _unifies(im.trigger.lit, tevent.lit, im.unif):
                    idx += 1
                    im = ims[idx]
                    found = True
            tevent = im.trigger
            seq = ims[idx + 1:]
        ft = Trigger("-", tevent.kind, tevent.lit)
        it = iter(seq)
        while not pl.has_candidate(ft):
            nxt = next(it, None)
            if nxt is None:
                break
            tevent = nxt.trigger
            ft = Trigger("-", tevent.kind, tevent.lit)
        if tevent.kind and pl.has_candidate(ft):
            return Event(ft, i)
        return None

    def generate_goal_deletion(self, i: Intention, annots, step: Optional[BodyStep] = None,
                               notify: bool = True) -> bool:
        """The failure event of i's top goal; notify=False: the caller tells the goal listeners."""
        im = i.peek()
        if im is None:
            return False
        fe = self.find_event_for_failure(i, im.trigger)
        relevant = fe is not None
        if fe is None:
            fe = Event(im.trigger, i)
        if notify and self.C.goals is not None and fe.trigger.kind:
            self.C.goals.failed(i, im, failure_reason(annots), relevant)
        cur = im.current()
        extra = list(annots or error_annots("unknown", ""))
        if cur is not None:
            body = capply(cur.term, im.unif) if cur.kind not in (IF, WHILE, FOR) else Struct("if")
            extra.append(Struct("code", (body,)) if type(body) is Struct else Struct("code", (Str(str(body)),)))
            extra.append(Struct("code_line", (_num(cur.line),)))
            extra.append(Struct("code_src", (Str(self.source_file),)))
        fe.trigger = Trigger(fe.trigger.op, fe.trigger.kind, fe.trigger.lit.add_annots(extra))
        if fe.trigger.kind:
            if relevant:
                self.C.add_event(fe)
            else:
                log.warning("No failure event was generated for %s\n%s", fe.trigger, i)
        else:
            log.warning("Could not finish intention: %s\tTrigger: %s", i, fe.trigger)
        return relevant

    # -- messages -------------------------------------------------------------------------------
    def proc_msg(self) -> None:
        C = self.C
        if not C.MB:
            return
        m = self.select_message(C.MB)
        if m is None:
            return
        if isinstance(m, str):
            try:
                m = parse_message(m)
            except MessageError as e:
                log.warning("dropping message: %s", e)
                return
        content = m.content
        if m.in_reply_to is not None and m.in_reply_to in C.PI:
            self._resume_sync_ask(m, content)
            return
        if not self.soc_acc(m):
            return
        sender = "self" if m.sender == self.name else m.sender
        if type(content) is Struct and m.ilf in ("achieve", "tell", "signal") and not self.pl.user_kqml:
            lit = nested_source(content, Struct(sender))
            if m.ilf == "achieve":
                C.add_event(Event(Trigger("+", "!", lit)))
            elif m.ilf == "signal":
                # an event handled by `+content` plans that changes no belief
                C.add_event(Event(Trigger("+", "", lit.add_annots((Struct("signal"),)))))
            else:
                self.add_bel(lit)
            return
        rec = Struct("kqml_received", (Struct(sender), Struct(m.ilf), content, Struct(m.mid or "mid")),
                     (SOURCE_SELF,))
        C.add_event(Event(Trigger("+", "!", rec)))

    def _resume_sync_ask(self, m: Message, content: Term) -> None:
        i = self.C.PI[m.in_reply_to]
        im = i.peek()
        receivers = list_items(capply(im.current().term.args[0], im.unif))
        if receivers is not None:
            # an ask of several agents resumes with the list of answers once all have answered
            answers = self._ask_answers.setdefault(m.in_reply_to, [])
            answers.append(self._answer(m, im, content))
            if len(answers) < len(receivers):
                return
            content = make_list(self._ask_answers.pop(m.in_reply_to))
        else:
            content = self._answer(m, im, content)
        del self.C.PI[m.in_reply_to]
        self._resume_with(i, im, content, m.in_reply_to)

    def _answer(self, m: Message, im: IntendedMeans, content: Term) -> Term:
        """The reply's content as the asking .send binds it (Jason's applyProcMsg)."""
        send = im.current().term
        perf = str(capply(send.args[1], im.unif))
        if m.ilf == "untell" and perf == "askOne":
            content = Struct("false")
        elif type(content) is Struct:
            content = nested_source(content, Struct(m.sender))
        elif perf == "askAll":
            items = list_items(content) or []
            content = make_list([nested_source(x, Struct(m.sender)) for x in items])
        return content

    def _resume_with(self, i: Intention, im: IntendedMeans, content: Term, mid: str = "") -> None:
        send = im.current().term
        im.remove_current()
        u2 = dict(im.unif)
        if unify(send.args[3], content, u2):
            im.unif = u2
            self.C.add_running(i)
            if self.C.goals is not None:
                self.C.goals.top(i, "executing", Struct("ask_answer", (Str(mid),)))
        else:
            i.stack[-1].steps.append(BodyStep(INTERNAL, send))
            self.generate_goal_deletion(i, error_annots("ask_failed", f"reply {content} does not unify"))

    def next_mid(self) -> str:
        self.mid_counter += 1
        return f"mid{self.mid_counter}"

    # -- .wait timers -----------------------------------------------------------------------------
    def _check_timers(self) -> None:
        if self.waiters:
            self._check_waiters()
        if not self.timers:
            return
        now = self.clock()
        due = [t for t in self.timers if t[0] <= now]
        if not due:
            return
        self.timers = [t for t in self.timers if t[0] > now]
        for _, key, on_timeout in due:
            on_timeout(key)

    def _check_waiters(self) -> None:
        keep = []
        for cond, key, resume in self.waiters:
            if key not in self.C.PI:
                continue
            im = self.C.PI[key].peek()
            if im is None:  # its goal was achieved or dropped meanwhile (.succeed_goal)
                del self.C.PI[key]
                continue
            if isinstance(cond, PlanTerm):
                trig = cond.trigger
                hit = None
                for e in (self.C.E if trig is not None else ()):
                    u2 = dict(im.unif)
                    if e.trigger.op == trig.op and e.trigger.kind == trig.kind and \
                            unify(trig.lit, e.trigger.lit, u2):
                        hit = u2
                        break
            else:
                hit = first(cond, self, dict(im.unif))
            if hit is not None:
                # Jason's WaitEvent unifies into the plan's own unifier: the bindings stay
                im.unif = hit
                self.timers = [t for t in self.timers if t[1] != key]
                resume(key)
            else:
                keep.append((cond, key, resume))
        self.waiters = keep

    # -- inspection -------------------------------------------------------------------------------
    def beliefs(self) -> List[Struct]:
        return [b for b in self.bb if type(b) is Struct]

    def events(self) -> List[Event]:
        return list(self.C.E) + ([self.C.AE] if self.C.AE else [])

    def intentions(self) -> List[Intention]:
        return self.C.all_intentions()

    def _note(self, what: str, obj) -> None:
        if self.settings.verbose:
            log.debug("cycle %d %s %s", self.cycle, what, obj)
        for cb in self.listeners:
            cb(f"cycle {self.cycle} {what} {obj}")


def _num(n):
    from ..syntax.terms import Num
    return Num(n)


def _insert_front(im: IntendedMeans, body) -> None:
    """Steps to run next (the current step has already been removed)."""
    im.steps.extend(reversed(body))


def _unifies(a: Term, b: Term, u: Unifier) -> bool:
    return unify(a, b, dict(u))


def _calls(im: IntendedMeans, lit: Term) -> bool:
    st = im.steps[-1] if im.steps else None
    return st is not None and st.kind == ACHIEVE and type(st.term) is not Var and \
        unify(st.term, lit, dict(im.unif))


def _return_values(im: IntendedMeans, step: BodyStep, top_lit: Term) -> None:
    """Bindings the finished sub-goal made flow back into the caller (joinRenamedVars)."""
    goal = step.term
    if type(goal) is Var:
        goal = capply(goal, im.unif)  # `?CA` / `!G` with the goal in a variable (kqml askOne)
    if type(goal) is not Struct or type(top_lit) is not Struct:
        return
    u = im.unif
    u2 = dict(u)
    if unify(Struct(goal.functor, goal.args, (), goal.neg, goal.ns),
             Struct(top_lit.functor, top_lit.args, (), top_lit.neg, top_lit.ns), u2):
        im.unif = u2
        return
    if len(goal.args) == len(top_lit.args):
        for x, y in zip(goal.args, top_lit.args):
            u3 = dict(u2 := im.unif)
            if unify(x, y, u3):
                im.unif = u3
