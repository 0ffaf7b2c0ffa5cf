"""The agent's mind as data: snapshots (JSON-ready dicts), the diff between two, and a diff applied.

Jason's mind inspector shows an agent's beliefs, events, intentions and last selections as HTML;
here the same content is plain data, so a ROS topic, a bag, a terminal or a web page can carry it:

    {"agent": "0", "cycle": 220,
     "beliefs":    [{"literal": "battery(ok)", "annots": [], "sources": ["percept"]}, ...],  sorted
     "events":     [{"trigger": "+!goTo(post4,1)[source(self)]", "intention": 3}, ...],    queue order
     "intentions": [{"id": 3, "state": "running",                                       queue order
                     "stack": [{"trigger": "+!followPath[source(self)]", "plan": "l__22", "line": 160,
                                "next": "drive(forward)"}, ...]}, ...],                   top first
     "actions":    [{"action": "drive(forward)", "intention": 3}],     waiting for their feedback
     "mailbox":    ["<m2,user,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>"],
     "selected":   {"event": "+!followPath[source(self)]", "option": {"plan": "l__22", "line": 160},
                    "intention": 3}}                                    the last cycle's, null if none

An intention's state: `running` (in the queue), `atomic`, `waiting_event` (its subgoal or belief
update is a queued event), `waiting_action` (an action's feedback), `suspended` (.wait, .suspend,
an ask). A diff holds the cycle, the small sections that changed (whole), the beliefs added or changed
(`put`) and removed (`del`, by literal), and the intentions' order with, for each one that changed,
the top of its stack above the `keep` entries that did not: a mind changes little from one cycle
to the next, and an intention at its top.
"""
from __future__ import annotations

from typing import Any, Dict, List, NamedTuple, Optional, Tuple

from .semantics.circumstance import Intention
from .semantics.plan_library import label_key
from .semantics.unifier import capply
from .syntax.plans import IF, FOR, WHILE, _PREFIX
from .syntax.terms import Struct

Mind = Dict[str, Any]
SECTIONS = ("agent", "events", "actions", "mailbox", "selected")      # sent whole when changed
_CACHE_MAX = 20000


class SelectionRecorder:
    """What the agent selected in its latest cycle: the event, the option (plan) and the intention.

    Jason's selection functions are the agent's customisation points, so the recorder wraps the
    instance's own (the class, and any subclass override, still decide); the option is seen where
    it becomes an intended means. Atomic events and intentions bypass selection, as in Jason.
    """

    def __init__(self, agent) -> None:
        self.agent = agent
        self.event = self.option = self.intention = None     # (cycle, what)
        select_event, add_im, select_intention = agent.select_event, agent.add_im, agent.select_intention

        def recording_select_event(events):
            ev = select_event(events)
            self.event = (agent.cycle, ev.trigger if ev is not None else None)
            return ev

        def recording_add_im(ev, opt):
            self.option = (agent.cycle, opt.plan)
            return add_im(ev, opt)

        def recording_select_intention(intentions):
            i = select_intention(intentions)
            self.intention = (agent.cycle, i.id if i is not None else None)
            return i

        agent.select_event = recording_select_event
        agent.add_im = recording_add_im
        agent.select_intention = recording_select_intention

    def latest(self) -> Tuple:
        """(event trigger, plan, intention id) selected in the agent's current cycle, None for each not."""
        now = self.agent.cycle
        return tuple(r[1] if r is not None and r[0] == now else None
                     for r in (self.event, self.option, self.intention))


class Capture(NamedTuple):
    """A mind as references to the agent's own (immutable) terms: cheap to take between two cycles,
    turned into text later, off the reasoning thread if need be (`MindReader.render`)."""
    agent: str
    cycle: int
    beliefs: Tuple[Struct, ...]
    events: Tuple[Tuple[Any, Optional[int]], ...]                  # (trigger, intention id)
    intentions: Tuple[Tuple[int, str, Tuple[Tuple[Any, Any, Any, dict], ...]], ...]
    actions: Tuple[Tuple[Any, int], ...]                           # (action term, intention id)
    mailbox: Tuple[Any, ...]
    selected: Tuple[Any, Any, Optional[int]]


class Renderer:
    """Terms to text, each distinct (immutable) term rendered once: most of a mind repeats itself."""

    def __init__(self) -> None:
        self._text: Dict[Any, str] = {}
        self._belief: Dict[Struct, Dict[str, Any]] = {}

    def text(self, t) -> str:
        s = self._text.get(t)
        if s is None:
            if len(self._text) > _CACHE_MAX:
                self._text.clear()
            s = self._text[t] = str(t)
        return s

    def belief(self, b: Struct) -> Dict[str, Any]:
        d = self._belief.get(b)
        if d is None:
            if len(self._belief) > _CACHE_MAX:
                self._belief.clear()
            sources, annots = [], []
            for a in b.annots:
                if type(a) is Struct and a.functor == "source" and len(a.args) == 1:
                    sources.append(str(a.args[0]))
                else:
                    annots.append(str(a))
            d = self._belief[b] = {"literal": str(b.with_annots(())),
                                   "annots": annots, "sources": sources}
        return d


def _label(plan) -> Optional[str]:
    # as the plan library names it: a module's label with its namespace (m::l)
    return label_key(plan.label) if plan is not None and plan.label is not None else None


def _step_text(step, unif: dict) -> Optional[str]:
    if step is None:
        return None
    if step.kind in (IF, WHILE, FOR):
        return str(step)
    return _PREFIX[step.kind] + str(capply(step.term, unif))


class MindReader:
    """Captures of one agent's mind (`capture`, between cycles, never while one runs) and their
    rendering as data (`render`, from any one thread); `snapshot` is both."""

    def __init__(self, agent) -> None:
        self.agent = agent
        self.render_cache = Renderer()
        self.selections = SelectionRecorder(agent)

    def snapshot(self) -> Mind:
        return self.render(self.capture())

    def capture(self) -> Capture:
        agent, C = self.agent, self.agent.C
        events = list(C.E)
        if C.AE is not None:
            events.append(C.AE)
        beliefs = tuple(b for e in agent.bb.entries.values() for b in e.items if type(b) is Struct)
        actions = list(C.PA.values())
        if C.A is not None:
            actions.append(C.A)
        return Capture(agent.name, agent.cycle, beliefs,
                       tuple((e.trigger, e.intention.id if e.intention is not None else None) for e in events),
                       self._intentions(events),
                       tuple((a.term, a.intention.id) for a in actions), tuple(C.MB), self.selections.latest())

    def _intentions(self, events) -> Tuple:
        C = self.agent.C
        out = []
        seen = set()

        def add(i: Optional[Intention], state: str) -> None:
            if i is None or i.id in seen:
                return
            seen.add(i.id)
            # the step list and the bindings change as the intention runs: keep this cycle's
            out.append((i.id, state, tuple((im.trigger, im.plan, im.steps[-1] if im.steps else None, dict(im.unif))
                                           for im in reversed(i.stack))))

        for i in C.I:
            add(i, "running")
        add(C.AI, "atomic")
        for e in events:
            add(e.intention, "waiting_event")
        for a in C.PA.values():
            add(a.intention, "waiting_action")
        for i in C.PI.values():
            add(i, "suspended")
        for e in C.PE.values():
            add(e.intention, "suspended")
        return tuple(out)

    def render(self, c: Capture) -> Mind:
        r = self.render_cache
        ev, plan, sel_i = c.selected
        return {"agent": c.agent, "cycle": c.cycle,
                "beliefs": sorted((r.belief(b) for b in c.beliefs), key=lambda d: d["literal"]),
                "events": [{"trigger": r.text(t), "intention": i} for t, i in c.events],
                "intentions": [{"id": i, "state": state, "stack": [
                    {"trigger": r.text(t), "plan": _label(p), "line": p.line, "next": _step_text(step, u)}
                    for t, p, step, u in stack]} for i, state, stack in c.intentions],
                "actions": [{"action": r.text(t), "intention": i} for t, i in c.actions],
                "mailbox": [str(m) for m in c.mailbox],
                "selected": {"event": r.text(ev) if ev is not None else None,
                             "option": {"plan": _label(plan), "line": plan.line} if plan is not None else None,
                             "intention": sel_i}}


# -- diffs ----------------------------------------------------------------------------------------

def diff(old: Mind, new: Mind) -> Dict[str, Any]:
    """What turns `old` into `new` (apply(old, diff(old, new)) == new)."""
    d: Dict[str, Any] = {"cycle": new["cycle"]}
    changed = {k: new[k] for k in SECTIONS if old.get(k) != new.get(k)}
    if changed:
        d["set"] = changed
    before = {b["literal"]: b for b in old["beliefs"]}
    after = {b["literal"]: b for b in new["beliefs"]}
    put = [b for k, b in after.items() if before.get(k) != b]
    gone = [k for k in before if k not in after]
    if put or gone:
        d["beliefs"] = {"put": put, "del": gone}
    if old["intentions"] != new["intentions"]:
        d["intentions"] = _intentions_diff(old["intentions"], new["intentions"])
    return d


def _intentions_diff(old: List[dict], new: List[dict]) -> Dict[str, Any]:
    """The intentions' order, and for each that changed its state and the top of its stack: an
    intention runs at its top, so the bottom of its stack (`keep` entries) is most often as it was."""
    by_id = {i["id"]: i for i in old}
    changed = []
    for i in new:
        o = by_id.get(i["id"])
        if o == i:
            continue
        old_stack, stack = o["stack"] if o is not None else [], i["stack"]
        keep = 0
        while keep < min(len(old_stack), len(stack)) and old_stack[-1 - keep] == stack[-1 - keep]:
            keep += 1
        changed.append({"id": i["id"], "state": i["state"], "keep": keep, "top": stack[:len(stack) - keep]})
    return {"order": [i["id"] for i in new], "changed": changed}


def apply(base: Mind, d: Dict[str, Any]) -> Mind:
    """The mind `d` was taken against `base` to reach (base itself is left unchanged)."""
    out = dict(base)
    out["cycle"] = d["cycle"]
    out.update(d.get("set", {}))
    b = d.get("beliefs")
    if b:
        beliefs = {x["literal"]: x for x in base["beliefs"]}
        for k in b.get("del", ()):
            beliefs.pop(k, None)
        for x in b.get("put", ()):
            beliefs[x["literal"]] = x
        out["beliefs"] = sorted(beliefs.values(), key=lambda x: x["literal"])
    i = d.get("intentions")
    if i:
        by_id = {x["id"]: x for x in base["intentions"]}
        for c in i["changed"]:
            old_stack = by_id[c["id"]]["stack"] if c["id"] in by_id else []
            kept = old_stack[len(old_stack) - c["keep"]:] if c["keep"] else []
            by_id[c["id"]] = {"id": c["id"], "state": c["state"], "stack": list(c["top"]) + kept}
        out["intentions"] = [by_id[k] for k in i["order"]]
    return out


# -- text -----------------------------------------------------------------------------------------

def render_text(mind: Mind) -> str:
    """The mind for a terminal: one section per part, the way Jason's inspector lays it out."""
    lines = [f"agent {mind['agent']}, cycle {mind['cycle']}", "", f"beliefs ({len(mind['beliefs'])}):"]
    for b in mind["beliefs"]:
        extra = b["annots"] + [f"source({s})" for s in b["sources"]]
        lines.append(f"  {b['literal']}" + (f"[{','.join(extra)}]" if extra else ""))
    lines.append(f"events ({len(mind['events'])}):")
    for e in mind["events"]:
        lines.append(f"  {e['trigger']}" + (f"  (intention {e['intention']})" if e["intention"] is not None else ""))
    lines.append(f"intentions ({len(mind['intentions'])}):")
    for i in mind["intentions"]:
        lines.append(f"  intention {i['id']} {i['state']}:")
        for im in i["stack"]:
            where = f"@{im['plan']}" + (f" (line {im['line']})" if im.get("line") else "")
            nxt = f"  next: {im['next']}" if im["next"] is not None else "  (done)"
            lines.append(f"    {im['trigger']}  {where}{nxt}")
    lines.append(f"pending actions ({len(mind['actions'])}):")
    for a in mind["actions"]:
        lines.append(f"  {a['action']}  (intention {a['intention']})")
    lines.append(f"mailbox ({len(mind['mailbox'])}):")
    lines.extend(f"  {m}" for m in mind["mailbox"])
    sel = mind["selected"]
    opt = sel["option"]
    lines.append("selected in this cycle:")
    lines.append(f"  event: {sel['event'] if sel['event'] is not None else '-'}")
    lines.append(f"  option: " + (f"@{opt['plan']} (line {opt['line']})" if opt else "-"))
    lines.append(f"  intention: {sel['intention'] if sel['intention'] is not None else '-'}")
    return "\n".join(lines) + "\n"
