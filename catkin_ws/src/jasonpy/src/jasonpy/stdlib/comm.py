"""Communication internal actions: .send, .broadcast, and the askOne/askAll belief lookup."""
from __future__ import annotations

from ..semantics.message import Message
from ..semantics.reasoning_cycle import IAError, SuspendIntention
from ..semantics.logic import solve
from ..semantics.unifier import capply, rename_vars, unify
from ..syntax.plans import Rule
from ..syntax.terms import SOURCE_SELF, Num, Str, Struct, Var, list_items, make_list
from . import internal_action


def _name(t) -> str:
    return t.val if type(t) is Str else str(t)


@internal_action(".send")
def send(ag, args, u):
    if len(args) < 3:
        raise IAError(".send needs receiver, performative and content", "wrong_arguments")
    rec, ilf, content = args[0], args[1], args[2]
    if type(rec) is Var or type(ilf) is Var:
        raise IAError(".send: receiver and performative must be ground", "wrong_arguments")
    perf = _name(ilf)
    mid = ag.next_mid()
    irt = None
    sync = False
    if len(args) >= 4:
        if perf.startswith("ask"):
            sync = True
            mid = "sa" + ag.next_mid()
        else:
            irt = _name(args[3])
    receivers = list_items(rec)
    if receivers is None:
        receivers = [rec]
    for r in receivers:
        ag.arch.send(Message(perf, ag.name, _name(r), content, mid, irt))
    if sync:
        i = ag.C.SI
        ag.C.PI[mid] = i
        if ag.C.goals is not None:
            ag.C.goals.top(i, "waiting", Struct("waiting_ask"))
        if len(args) >= 5:
            if type(args[4]) is not Num:
                raise IAError(f"the 5th argument of .send must be a timeout in ms, not {args[4]}",
                              "wrong_arguments")
            ag.timers.append((ag.clock() + args[4].val / 1000.0, mid,
                              lambda key: _ask_timed_out(ag, key, type(rec) is not Var and
                                                         list_items(rec) is not None)))
        raise SuspendIntention()
    return True


@internal_action(".broadcast")
def broadcast(ag, args, u):
    ilf, content = args[0], args[1]
    ag.arch.broadcast(Message(_name(ilf), ag.name, None, content, ag.next_mid()))
    return True


@internal_action(".kqml_bel_no_source_self")
def bel_no_source_self(ag, args, u):
    """Beliefs matching the content whatever their annotations, answered without source(self) and
    without the namespace (the KQML plans put it back, `NS::Ans`)."""
    content, ans = args
    if type(content) is not Struct:
        return
    pattern = content.with_annots(())
    for b in list(ag.bb.candidates(pattern)):
        if type(b) is Rule:
            # Jason's query `Content[|LA]` is answered by rules too: the head, as solved
            yield from _by_rule(ag, b, pattern, ans, u)
            continue
        if type(b) is not Struct:
            continue
        u2 = dict(u)
        if unify(pattern, b, u2):
            answer = Struct(b.functor, b.args, tuple(a for a in b.annots if a != SOURCE_SELF), b.neg)
            if unify(ans, answer, u2):
                yield u2


def _by_rule(ag, rule, pattern, ans, u):
    m = {}
    head = rename_vars(rule.head, m)
    body = rename_vars(rule.body, m)
    u2 = dict(u)
    if not unify(pattern, head.with_annots(()), u2):
        return
    for s in solve(body, ag, u2):
        answer = capply(pattern, s).with_annots(
            tuple(a for a in head.annots if a != SOURCE_SELF)).with_ns(None)
        s2 = dict(s)
        if unify(ans, answer, s2):
            yield s2


def _ask_timed_out(ag, mid: str, to_list: bool) -> None:
    """Jason: still unanswered, the ask binds `timeout` (a list ask: the answers so far)."""
    i = ag.C.PI.pop(mid, None)
    if i is None:
        return
    answers = ag._ask_answers.pop(mid, [])
    im = i.peek()
    send = im.current().term
    im.remove_current()
    u2 = dict(im.unif)
    if unify(send.args[3], make_list(answers) if to_list else Struct("timeout"), u2):
        im.unif = u2
    ag.C.add_running(i)
    if ag.C.goals is not None:
        ag.C.goals.top(i, "executing", Struct("send_ask_msg_timeout"))
