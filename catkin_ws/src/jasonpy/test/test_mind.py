"""jasonpy.mind: what a snapshot holds, that diffs rebuild every cycle's mind, and that watching
an agent changes nothing it does."""
import json
from pathlib import Path

from jasonpy import Agent, AgentArchitecture, ScriptedArchitecture
from jasonpy.asl_debug import run
from jasonpy.mind import MindReader, apply, diff, render_text

CONFORMANCE = Path(__file__).resolve().parent / "conformance"


class HeldActions(AgentArchitecture):
    """Actions wait for feedback the test gives; perceptions and mail as the test sets them."""

    def __init__(self):
        self.percepts, self.mail, self.acted = [], [], []

    def perceive(self):
        return self.percepts

    def check_mail(self):
        out, self.mail = self.mail, []
        return out

    def act(self, action):
        self.acted.append(action)


PROGRAM = """
dock(post5)[certain].
!start.
+!start <- !go(post1).
+!go(P) : battery(ok) <- drive(P); !go(P).
+!go(P) <- .wait(10000).
"""


def test_snapshot_holds_beliefs_events_intentions_actions_mailbox_and_selections():
    arch = HeldActions()
    agent = Agent.from_text(PROGRAM, arch=arch)
    reader = MindReader(agent)
    arch.percepts = ["battery(ok)"]
    agent.reasoning_cycle()                       # +!start adopted, its first step posts +!go(post1)
    m = reader.snapshot()
    assert m["cycle"] == 1 and m["agent"] == "0"
    assert {"literal": "dock(post5)", "annots": ["certain"], "sources": ["self"]} in m["beliefs"]
    assert {"literal": "battery(ok)", "annots": [], "sources": ["percept"]} in m["beliefs"]
    # the percept's event waits behind: handling +!start ended the cycle's deliberation
    assert [e["trigger"] for e in m["events"]] == ["+battery(ok)[source(percept)]", "+!go(post1)[source(self)]"]
    (i,) = m["intentions"]
    assert i["state"] == "waiting_event"
    assert [e["intention"] for e in m["events"]] == [None, i["id"]]
    assert m["selected"]["event"] == "+!start[source(self)]"
    assert m["selected"]["intention"] == i["id"]
    agent.reasoning_cycle()                       # +!go(post1) adopted: drive(post1) is executed
    arch.mail.append("<m1,user,tell,0,x>")        # taken by the next cycle, one message a cycle
    arch.mail.append("<m2,user,tell,0,y>")
    m = reader.snapshot()
    (i,) = m["intentions"]
    assert i["state"] == "waiting_action"
    assert [im["trigger"] for im in i["stack"]] == ["+!go(post1)[source(self)]", "+!start[source(self)]"]
    assert i["stack"][0]["next"] == "drive(post1)" and i["stack"][0]["line"] == 5
    assert i["stack"][1]["next"] == "!go(post1)"
    assert m["actions"] == [{"action": "drive(post1)", "intention": i["id"]}]
    assert m["selected"]["option"]["line"] == 5
    agent.reasoning_cycle()
    m = reader.snapshot()
    assert m["mailbox"] == ["<m2,user,tell,0,y>"]
    assert {"literal": "x", "annots": [], "sources": ["user"]} in m["beliefs"]
    json.dumps(m)                                 # all of it is JSON


def test_nothing_selected_in_a_cycle_shows_as_none():
    agent = Agent.from_text("+b <- act.\n", arch=HeldActions())
    reader = MindReader(agent)
    agent.reasoning_cycle()
    assert reader.snapshot()["selected"] == {"event": None, "option": None, "intention": None}
    assert reader.snapshot()["intentions"] == []


def test_a_suspended_intention_is_shown_as_such():
    arch = HeldActions()
    arch.percepts = []
    agent = Agent.from_text(PROGRAM, arch=arch)
    reader = MindReader(agent)
    for _ in range(3):
        agent.reasoning_cycle()                   # no battery(ok): +!go runs .wait(10000)
    assert [i["state"] for i in reader.snapshot()["intentions"]] == ["suspended"]


def _replay(name, program):
    lines = (CONFORMANCE / "scenarios" / f"{name}.percepts").read_text().split("\n")[:-1]
    inbox = ScriptedArchitecture.read_inbox((CONFORMANCE / "scenarios" / f"{name}.inbox").read_text())
    arch = ScriptedArchitecture(lines, inbox)
    agent = Agent.from_file(program, arch=arch)
    return agent, arch, lines


def test_diffs_rebuild_the_mind_of_every_cycle():
    agent, _, lines = _replay("b_low_battery_mission", CONFORMANCE / "listings.asl")
    reader = MindReader(agent)
    first = rebuilt = reader.snapshot()
    full_bytes = diff_bytes = 0
    for _ in lines:
        agent.reasoning_cycle()
        new = reader.snapshot()
        d = diff(first if rebuilt is None else rebuilt, new)
        rebuilt = apply(rebuilt, d)
        assert rebuilt == new
        full_bytes += len(json.dumps(new))
        diff_bytes += len(json.dumps(d))
    assert diff_bytes < full_bytes * 0.7
    assert apply(first, diff(first, first)) == first


def test_watching_an_agent_changes_none_of_its_trace():
    name = "b_low_battery_mission_L"
    agent, arch, lines = _replay(name, CONFORMANCE / "listings.asl")
    reader = MindReader(agent)
    for _ in lines:
        agent.reasoning_cycle()
        reader.snapshot()
    assert arch.trace == run(CONFORMANCE / "listings.asl", CONFORMANCE / "scenarios" / f"{name}.percepts",
                             CONFORMANCE / "scenarios" / f"{name}.inbox")


def test_text_lists_every_section():
    agent, _, lines = _replay("a_full_mission", CONFORMANCE / "listings.asl")
    reader = MindReader(agent)
    for _ in lines[:30]:
        agent.reasoning_cycle()
    text = render_text(reader.snapshot())
    assert text.startswith("agent 0, cycle 30\n")
    for section in ("beliefs (", "events (", "intentions (", "pending actions (", "mailbox (",
                    "selected in this cycle:"):
        assert section in text
    assert "dockStation(post5)[source(user)]" in text
