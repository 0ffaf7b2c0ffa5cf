"""Goal and intention internal actions: .drop_*, .desire, .intend, .succeed_goal, .fail_goal, .suspend, .resume, .wait."""
from __future__ import annotations

import logging

from ..semantics.circumstance import Event
from ..semantics.reasoning_cycle import IAError, SuspendIntention, error_annots
from ..semantics.unifier import capply, unify
from ..syntax.plans import Trigger
from ..syntax.terms import Num, PlanTerm, Struct
from . import internal_action

log = logging.getLogger("jasonpy")
_SUSPEND_IA = Struct("suspend_ia")
_RESUME_IA = Struct("resume_ia")
_DROP_BY_FAIL_GOAL = Struct("drop_by_fail_goal")


def _goal_matches(pattern, lit) -> bool:
    return unify(pattern, lit, {})


def _im_goal(im):
    t = im.trigger
    return t.lit if t.kind == "!" and t.op == "+" else None


def _intends(C, pattern):
    for i in C.all_intentions():
        for im in i:
            g = _im_goal(im)
            if g is not None and _goal_matches(pattern, g):
                yield i, im


@internal_action(".intend")
def intend(ag, args, u):
    pat = args[0]
    seen = []
    for i, im in _intends(ag.C, pat):
        u2 = dict(u)
        if unify(pat, im.trigger.lit, u2) and im.trigger.lit not in seen:
            seen.append(im.trigger.lit)
            yield u2


@internal_action(".desire")
def desire(ag, args, u):
    pat = args[0]
    C = ag.C
    for ev in list(C.E) + ([C.AE] if C.AE else []):
        t = ev.trigger
        if t.kind == "!" and t.op == "+":
            u2 = dict(u)
            if unify(pat, t.lit, u2):
                yield u2
    yield from intend(ag, args, u)


def _drop_intention(ag, i) -> None:
    C = ag.C
    # Jason's Circumstance.dropIntention: one "dropped" per place the intention leaves
    drops = sum(1 for e in C.E if e.intention is i)
    C.E = type(C.E)(e for e in C.E if e.intention is not i)
    if C.AE is not None and C.AE.intention is i:
        C.AE = None
        drops += 1
    drops += C.PA.pop(i.id, None) is not None
    drops += C.drop_running(i)
    if C.SI is i:
        C.SI = None
        i.stack.clear()
    keys = [k for k, v in C.PI.items() if v is i]
    for k in keys:
        del C.PI[k]
    drops += bool(keys)
    if C.goals is not None:
        for _ in range(drops):
            C.goals.dropped(i)


@internal_action(".drop_intention")
def drop_intention(ag, args, u):
    C = ag.C
    if not args:
        i = C.SI
        if i is not None:
            i.stack.clear()
        return True
    pat = args[0]
    for i in list(C.all_intentions()):
        if any(_im_goal(im) is not None and _goal_matches(pat, _im_goal(im)) for im in i):
            if i is C.SI:
                i.stack.clear()
                continue
            _drop_intention(ag, i)
    return True


@internal_action(".drop_desire")
def drop_desire(ag, args, u):
    pat = args[0]
    C = ag.C
    keep = []
    for e in C.E:
        t = e.trigger
        if t.kind == "!" and t.op == "+" and _goal_matches(pat, t.lit):
            continue
        keep.append(e)
    C.E = type(C.E)(keep)
    return drop_intention(ag, args, u)


def _dropped(C, intentions) -> None:
    if C.goals is not None:
        for i in intentions:
            if i is not None:
                C.goals.dropped(i)


@internal_action(".drop_all_desires")
def drop_all_desires(ag, args, u):
    C = ag.C
    drop_all_intentions(ag, args, u)
    # Jason's clearEvents(true): every event's intention is told it is dropped, goal events go
    _dropped(C, [e.intention for e in C.E])
    C.E = type(C.E)(e for e in C.E if not (e.trigger.kind == "!" and e.trigger.op == "+"))
    return True


@internal_action(".drop_all_intentions")
def drop_all_intentions(ag, args, u):
    C = ag.C
    # in Jason's order: running, pending intentions, pending actions, internal events
    _dropped(C, list(C.I))
    _dropped(C, list(C.PI.values()))
    _dropped(C, [a.intention for a in C.PA.values()])
    _dropped(C, [e.intention for e in C.E] + ([C.AE.intention] if C.AE is not None else []))
    C.I.clear()
    C.AI = None
    C.PI.clear()
    C.PA.clear()
    C.E = type(C.E)(e for e in C.E if e.intention is None)
    C.AE = None
    C.PE.clear()
    ag.timers = []
    return True


@internal_action(".drop_all_events")
def drop_all_events(ag, args, u):
    _dropped(ag.C, [e.intention for e in ag.C.E])
    ag.C.E.clear()
    return True


def _finish_goal_in_events(ag, pat, fail: bool) -> None:
    """The goal only an event so far (`!g` not yet planned, `!!g`): Jason's dropInEvent."""
    C = ag.C
    goals = C.goals
    pending = list(C.PE.values())
    for e in list(C.E) + ([C.AE] if C.AE is not None else []) + pending:
        i = e.intention
        if i is not None and _has_goal(i, pat):
            continue  # the intention's own goal: done below, as for any intention
        t = e.trigger
        lit = capply(t.lit, i.peek().unif) if i is not None and i.stack else t.lit
        if not (t.op == "+" and t.kind == "!" and unify(pat, lit, {})):
            continue
        if fail:
            if goals is not None:
                goals.changed(t.lit, "!", "failed", _DROP_BY_FAIL_GOAL)
            e.trigger = Trigger("-", t.kind, t.lit)  # it stays in E, now a failure event
            continue
        removed = C.AE is e or e in C.E  # a suspended one (in PE) stays there, as in Jason
        if C.AE is e:
            C.AE = None
        elif removed:
            C.E.remove(e)
        if goals is not None:
            if i is not None and removed:  # Jason's removeEvent tells the listeners
                goals.dropped(i)
            goals.finished(t, "achieved")
        if i is not None:
            i.peek().remove_current()
            ag.clr_int(i)
            C.add_running(i)


def _finish_goal(ag, pat, fail: bool):
    """Shared by .succeed_goal/.fail_goal: act on the first intention with a matching goal."""
    C = ag.C
    _finish_goal_in_events(ag, pat, fail)
    goals = C.goals
    for i in list(C.all_intentions()):
        ims = list(i)
        for depth, im in enumerate(ims):
            g = _im_goal(im)
            if g is None or not _goal_matches(pat, g):
                continue
            if fail:
                while i.peek() is not im:
                    i.pop()
                was_running = ag.C.drop_running(i)
                if goals is not None:
                    goals.changed(im.trigger.lit, im.trigger.kind, "failed", _DROP_BY_FAIL_GOAL)
                relevant = ag.generate_goal_deletion(i, error_annots("fail_goal", ".fail_goal"), notify=False)
                if goals is not None:
                    if not relevant:
                        goals.finished(im.trigger, None)
                    if was_running:  # Jason's dropRunningIntention: the goals below im end, dropped
                        for below in reversed(i.stack[:-1]):
                            if below.trigger.op == "+" and below.trigger.kind:
                                goals.finished(below.trigger, "dropped")
                if C.SI is i:
                    i.stack.clear()
            else:
                while i.peek() is not im:
                    i.pop()
                i.pop()
                if goals is not None:
                    goals.finished(im.trigger, "achieved")
                if i.stack and C.SI is not i:
                    # the running intention: its `!g` step goes when the action returns (Jason)
                    i.peek().remove_current()
                if C.SI is not i:
                    C.drop_running(i)
                    C.PA.pop(i.id, None)
                    if i.stack:
                        C.add_running(i)
            break
    return True


@internal_action(".succeed_goal")
def succeed_goal(ag, args, u):
    return _finish_goal(ag, args[0], fail=False)


@internal_action(".fail_goal")
def fail_goal(ag, args, u):
    return _finish_goal(ag, args[0], fail=True)


@internal_action(".suspend")
def suspend(ag, args, u):
    C = ag.C
    if not args:
        i = C.SI
        C.PI[f"suspended-{i.id}"] = i
        if C.goals is not None:
            C.goals.top(i, "suspended", _SUSPEND_IA)
        i.peek().remove_current()
        raise SuspendIntention()
    pat = args[0]
    for k, i in list(C.PI.items()):
        # waiting (.wait, an ask): it stays where it is, and stays suspended once the wait ends
        if not k.startswith("suspended-") and _has_goal(i, pat):
            i.suspended_ia = True
            if C.goals is not None:
                C.goals.changed(pat, "!", "suspended", _SUSPEND_IA)
    for i in list(C.I):
        if _has_goal(i, pat):
            C.drop_running(i)
            C.PI[f"suspended-{i.id}"] = i
            if C.goals is not None:
                C.goals.top(i, "suspended", _SUSPEND_IA)
    _suspend_events(C, pat)
    return True


def _event_is(e, pat) -> bool:
    t = e.trigger
    return t.op == "+" and t.kind == "!" and unify(pat, t.lit, {})


def _suspend_events(C, pat) -> None:
    """A goal still an event (not yet planned) waits in PE until .resume (Jason's addPendingEvent)."""
    c = 0
    for e in list(C.E) + ([C.AE] if C.AE is not None else []):
        i = e.intention
        if _event_is(e, pat) or (i is not None and _has_goal(i, pat)):
            if C.AE is e:
                C.AE = None
            else:
                C.E.remove(e)
            C.PE[f"suspended-{e.trigger}{c}"] = e
            c += 1
            if i is not None:
                i.suspended_ia = True
            t = e.trigger
            if C.goals is not None and t.op == "+" and t.kind:
                C.goals.changed(t.lit, t.kind, "suspended", _SUSPEND_IA)


def _has_goal(i, pat) -> bool:
    return any(_im_goal(im) is not None and _goal_matches(pat, _im_goal(im)) for im in i)


@internal_action(".resume")
def resume(ag, args, u):
    C = ag.C
    pat = args[0]
    for k, i in list(C.PI.items()):
        if k.startswith("suspended-") and _has_goal(i, pat):
            i.suspended_ia = False
            if C.goals is not None:
                C.goals.top(i, "resumed", _RESUME_IA)
            del C.PI[k]
            C.add_running(i)
            if C.goals is not None:
                C.goals.top(i, "executing")
        elif i.suspended_ia and _has_goal(i, pat):
            i.suspended_ia = False  # still waiting: only no longer suspended
            if C.goals is not None:
                C.goals.top(i, "resumed", _RESUME_IA)
                C.goals.top(i, "waiting", i.wait_reason)
    for k, e in list(C.PE.items()):
        i = e.intention
        if k.startswith("suspended-") and (_event_is(e, pat) or (i is not None and _has_goal(i, pat))):
            del C.PE[k]
            if C.goals is not None:
                if i is None:
                    C.goals.changed(e.trigger.lit, e.trigger.kind, "resumed", _RESUME_IA)
                else:
                    C.goals.top(i, "resumed", _RESUME_IA)
            C.add_event(e)
            if i is not None:
                i.suspended_ia = False
    return True


@internal_action(".wait")
def wait(ag, args, u):
    """`.wait(MS)`, `.wait(Condition)`, `.wait(Condition, MS)`, `.wait({+event}, MS)`."""
    C = ag.C
    i = C.SI
    timeout = None
    cond = None
    elapsed = None  # `.wait(E, MS, Elapsed)`: a timeout then resumes, binding the time waited
    if args and type(args[0]) is Num:
        timeout = args[0].val / 1000.0
    elif args:
        cond = args[0]
        if len(args) >= 2 and type(args[1]) is Num:
            timeout = args[1].val / 1000.0
        if len(args) == 3:
            elapsed = args[2]
    start = ag.clock()
    if cond is not None and not isinstance(cond, PlanTerm):
        from ..semantics.logic import first
        s = first(cond, ag, u)
        if s is not None:
            u.update(s)
            return True
    key = f"wait-{i.id}-{ag.cycle}"
    C.PI[key] = i
    if C.goals is not None:
        # Jason's pending reason: wait(IntentionId)[what is waited for]
        what = cond.trigger.lit if isinstance(cond, PlanTerm) and getattr(cond, "trigger", None) is not None \
            else cond if cond is not None else Struct("time", (Num(int(round((timeout or 0) * 1000))),))
        i.wait_reason = Struct("wait", (Num(i.id),), (what,))
        C.goals.top(i, "waiting", i.wait_reason)

    def resume_now(k, ok=True):
        intention = C.PI.pop(k, None)
        if intention is None:
            return
        if ok and elapsed is not None:
            im = intention.peek()
            u2 = dict(im.unif)
            if unify(elapsed, Num(int((ag.clock() - start) * 1000)), u2):
                im.unif = u2
        if ok and intention.suspended_ia:
            # Jason: back to PI under the suspension's key, until .resume
            intention.peek().remove_current()
            C.PI[f"suspended-{intention.id}"] = intention
            if C.goals is not None:
                C.goals.top(intention, "suspended", Struct(f"suspended-{intention.id}"))
        elif ok:
            intention.peek().remove_current()
            C.add_running(intention)
            if C.goals is not None:
                C.goals.top(intention, "executing")
        else:
            ag.generate_goal_deletion(intention, error_annots("wait_timeout", "timeout in .wait"))

    if timeout is not None:
        ag.timers.append((ag.clock() + timeout, key,
                          lambda k: resume_now(k, ok=cond is None or elapsed is not None)))
    if cond is not None:
        ag.waiters.append((cond, key, resume_now))
    raise SuspendIntention()


_ = (Event, Trigger, Struct, IAError)
