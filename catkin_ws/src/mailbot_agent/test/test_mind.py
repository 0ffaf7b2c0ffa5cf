"""mailbot_agent.mind without a master: the ~mind throttle, keyframes and diffs, requests, and readers
rebuilding the mind from messages (live, with gaps, and at a given cycle of a recording)."""
import json
import threading
from pathlib import Path

import pytest

from jasonpy import Agent, AgentArchitecture, ScriptedArchitecture
from jasonpy.mind import MindReader
from mailbot_agent.mind import MindMessageError, MindPublisher, MindTrack, mind_at_cycle

REPO = Path(__file__).resolve().parents[4]
SCENARIOS = REPO / "catkin_ws" / "src" / "jasonpy" / "test" / "conformance" / "scenarios"


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def _mission(name="a_full_mission"):
    lines = (SCENARIOS / f"{name}.percepts").read_text().split("\n")[:-1]
    inbox = ScriptedArchitecture.read_inbox((SCENARIOS / f"{name}.inbox").read_text())
    return Agent.from_file(REPO / "asl" / "mailbot.asl", arch=ScriptedArchitecture(lines, inbox)), lines


def _run(rate=2.0, keyframe_every=20, period=0.125, name="a_full_mission"):
    """Every line a cycle `period` s after the last; (publisher, messages, the snapshot of each cycle)."""
    agent, lines = _mission(name)
    clock = Clock()
    pub = MindPublisher(agent, rate, keyframe_every, clock=clock)
    shadow = MindReader(agent)         # what each cycle's mind was, for comparison
    messages, minds = [], {}
    for _ in lines:
        clock.t += period
        agent.reasoning_cycle()
        minds[agent.cycle] = shadow.snapshot()
        if pub.after_cycle():
            messages.append(pub.encode(pub.capture_now()))
    return pub, messages, minds


def test_default_rate_publishes_every_half_second_of_cycles():
    _, messages, minds = _run(rate=2.0, period=0.125)     # cycles at 8 Hz (a binary fraction: exact)
    cycles = [json.loads(m)["cycle"] for m in messages]
    assert cycles == list(range(1, len(minds) + 1, 4))


def test_rate_zero_publishes_nothing_but_requests_are_answered():
    pub, messages, _ = _run(rate=0)
    assert messages == []
    answer = json.loads(pub.encode(pub.capture_now(), request="tag1"))
    assert answer["keyframe"] and answer["request"] == "tag1" and answer["mind"]["cycle"] == answer["cycle"]


@pytest.mark.parametrize("rate,keyframe", [("fast", 20), (float("nan"), 20), (-1.0, 20), (True, 20), (2.0, 0),
                                           (2.0, 1.5), (2.0, "20")])
def test_bad_parameters_are_refused(rate, keyframe):
    agent, _ = _mission()
    with pytest.raises(ValueError, match="~mind_"):
        MindPublisher(agent, rate, keyframe)


def test_keyframes_come_every_n_messages_and_diffs_rebuild_each_published_mind():
    _, messages, minds = _run(rate=1000.0, keyframe_every=7)      # every cycle
    parsed = [json.loads(m) for m in messages]
    assert [p["keyframe"] for p in parsed] == [k % 7 == 0 for k in range(len(parsed))]
    assert [p["seq"] for p in parsed] == list(range(1, len(parsed) + 1))
    track = MindTrack()
    for text in messages:
        assert track.feed(text)
        assert track.mind == minds[track.mind["cycle"]]
    fulls = sum(len(json.dumps(minds[p["cycle"]])) for p in parsed)
    assert sum(len(m) for m in messages) < 0.7 * fulls


def test_a_reader_that_misses_a_diff_waits_for_the_next_keyframe():
    _, messages, minds = _run(rate=1000.0, keyframe_every=10)
    track = MindTrack()
    got = [track.feed(m) for k, m in enumerate(messages[:25]) if k != 13]
    # 0-12 whole, 14-19 (diffs after the gap) not, 20-24 whole again from the keyframe at 20
    assert got == [True] * 13 + [False] * 6 + [True] * 5
    assert track.gaps == 1 and track.mind == minds[json.loads(messages[24])["cycle"]]


def test_mind_at_a_cycle_of_a_recording():
    _, messages, minds = _run(rate=2.0, keyframe_every=4)
    mind, _ = mind_at_cycle(messages, 23)
    assert mind == minds[21]                 # published at 1, 5, ..., 21, 25: the last before 23
    mind, n = mind_at_cycle(messages)
    assert n == len(messages) and mind == minds[json.loads(messages[-1])["cycle"]]
    assert mind_at_cycle(messages[1:4], 20)[0] is None       # diffs only: nothing to rebuild from
    with pytest.raises(MindMessageError, match="not a mind message"):
        mind_at_cycle(["{\"cycle\": 3}"])


class Blocking(AgentArchitecture):
    """act() blocks until released: a cycle that is still running."""

    def __init__(self):
        self.in_act, self.release = threading.Event(), threading.Event()

    def act(self, action):
        self.in_act.set()
        assert self.release.wait(30)
        self.agent.action_feedback(action, True)


def test_a_request_never_reads_the_agent_in_the_middle_of_a_cycle():
    arch = Blocking()
    agent = Agent.from_text("!g.\n+!g <- act(1); act(2).\n", arch=arch)
    pub = MindPublisher(agent, 0)
    cycling = threading.Thread(target=agent.reasoning_cycle)
    cycling.start()
    assert arch.in_act.wait(30)
    got = []
    asking = threading.Thread(target=lambda: got.append(pub.capture_now()))
    asking.start()
    asking.join(0.3)
    assert asking.is_alive() and got == []   # still waiting for the cycle
    arch.release.set()
    cycling.join(30)
    asking.join(30)
    mind = pub.reader.render(got[0])
    assert mind["cycle"] == 1 and mind["actions"] == [{"action": "act(1)", "intention": mind["intentions"][0]["id"]}]
