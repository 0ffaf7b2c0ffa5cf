"""The live hub's fan-out (no server): who gets which event, robots batched per flush, a slow client dropped."""
import asyncio
import json

from mailbot_web import hub as hub_module
from mailbot_web.hub import LiveHub
from mailbot_web.users import Role, User
from mailbot_web.views import RequestView

ALICE, BOB, OLGA = User("alice", Role.STAFF), User("bob", Role.STAFF), User("olga", Role.OPERATOR)


def view(rid, requester, state="queued", updated=1.0, reason="requested"):
    return RequestView(rid, "post1", "post4", requester, "normal", 0.0, updated, state, "", 0, 0.0, 0.0, False, reason)


def drain(client):
    out = []
    while not client.queue.empty():
        text = client.queue.get_nowait()
        kind = text.split("\n")[0][len("event: "):]
        out.append((kind, json.loads(text.split("\n")[1][len("data: "):])))
    return out


def test_each_client_gets_what_it_may_see_once():
    async def run():
        hub = LiveHub(["mailbot1", "mailbot2"])
        loop = asyncio.get_running_loop()
        a, b, o = hub.connect(ALICE, loop), hub.connect(BOB, loop), hub.connect(OLGA, loop)
        hub.put_request(view(1, "alice"))
        hub.put_request(view(1, "alice"))                       # the same again: nothing new
        hub.put_request(view(1, "alice", "assigned", 2.0, "given to mailbot1"))
        hub.put_request(view(1, "alice", "queued", 1.5))         # older than what it has: dropped
        hub.put_mind("mailbot1", "agent mailbot1, cycle 1")
        for x in range(30):                                     # odometry at any rate: one event per flush
            hub.put_robot("mailbot1", x=round(x * 0.1, 1), y=0.0)
        hub.put_robot("mailbot2", battery=0.5)
        assert hub.flush_robots() == 2 and hub.flush_robots() == 0
        await asyncio.sleep(0)                                  # the call_soon_threadsafe hand-over
        got_a, got_b, got_o = drain(a), drain(b), drain(o)
        assert [(k, d["state"]) for k, d in got_a if k == "request"] == [("request", "queued"), ("request", "assigned")]
        assert [k for k, _ in got_b] == ["robots"]
        assert [k for k, _ in got_o] == ["request", "request", "mind", "robots"]
        robots = dict(got_a)["robots"]
        assert [(r["name"], r["x"], r["battery"]) for r in robots] == [("mailbot1", 2.9, None), ("mailbot2", None, 0.5)]
        assert [h["state"] for h in hub.request(1).history] == ["queued", "assigned"]
        assert [r.id for r in hub.requests_for(BOB)] == [] and [r.id for r in hub.requests_for(OLGA)] == [1]
        hub.disconnect(b)
        hub.put_robot("mailbot1", x=0.0)
        hub.flush_robots()
        await asyncio.sleep(0)
        assert drain(b) == [] and hub.clients == 2
    asyncio.run(run())


def test_a_client_that_does_not_keep_up_is_dropped_not_waited_for(monkeypatch):
    monkeypatch.setattr(hub_module, "QUEUE_SIZE", 3)

    async def run():
        hub = LiveHub(["mailbot1"])
        loop = asyncio.get_running_loop()
        slow, fast = hub.connect(OLGA, loop), hub.connect(OLGA, loop)
        for i in range(5):
            hub.put_mind("mailbot1", f"cycle {i}")
            await asyncio.sleep(0)
            drain(fast)
        assert slow.dropped and not fast.dropped
        assert slow.queue.qsize() == 3
    asyncio.run(run())
