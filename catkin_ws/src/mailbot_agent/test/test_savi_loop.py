"""Unit tests of the SAVI loop core: perception batching and blocking, inbox filters, actions and messages out."""
import threading
import time

import pytest

from jasonpy import AslSyntaxError
from mailbot_common.polling import wait_for
from mailbot_agent.savi import Inbox, PerceptionQueue, SaviLoop, build_agent


def make(tmp_path, program, agent_name="0", trusted=("user",)):
    path = tmp_path / "prog.asl"
    path.write_text(program)
    actions, outbox, warnings = [], [], []
    agent = build_agent(path, agent_name, trusted, actions.append, outbox.append, warn=warnings.append)
    queue = PerceptionQueue()
    return SaviLoop(agent, queue), queue, actions, outbox, warnings


# -- the perception queue ---------------------------------------------------------------------------

def test_take_returns_every_message_since_the_last_take_in_order():
    q = PerceptionQueue()
    for text in ["a(1)", "b(1) c(1)", ""]:
        q.put(text)
    assert q.take() == ["a(1)", "b(1) c(1)", ""]
    q.put("d(1)")
    assert q.take() == ["d(1)"]


def test_take_blocks_until_a_message_arrives():
    q = PerceptionQueue()
    threading.Timer(0.15, q.put, ("late(1)",)).start()
    start = time.monotonic()
    assert q.take(timeout=5) == ["late(1)"]
    assert time.monotonic() - start >= 0.1


def test_take_times_out_with_none_and_keeps_nothing():
    q = PerceptionQueue()
    assert q.take(timeout=0.05) is None
    assert len(q) == 0


def test_blocked_take_does_not_spin():
    q = PerceptionQueue()
    cpu = {}

    def consumer():
        t0 = time.thread_time()
        q.take(timeout=0.4)
        cpu["s"] = time.thread_time() - t0

    th = threading.Thread(target=consumer)
    th.start()
    th.join(5)
    assert cpu["s"] < 0.05, f"a blocked take used {cpu['s']:.3f} s of CPU in 0.4 s"


def test_close_wakes_a_blocked_take_at_once():
    q = PerceptionQueue()
    got = {}

    def consumer():
        got["v"] = q.take()             # no timeout: only close() can end it

    th = threading.Thread(target=consumer, daemon=True)
    th.start()
    # closed before the consumer blocks, take() would return at once and prove nothing: wait until
    # it waits on the condition (CPython's Condition keeps its waiters in _waiters)
    wait_for(lambda: q._cond._waiters, 10, period=0.005)
    assert q._cond._waiters and th.is_alive() and "v" not in got
    q.close()
    th.join(10)
    assert not th.is_alive(), "close() did not wake the blocked take"
    assert got["v"] is None
    assert q.take(timeout=1) is None


def test_concurrent_bursts_lose_nothing_and_keep_each_senders_order():
    q = PerceptionQueue()
    n, senders = 3000, 4
    seen = []
    done = threading.Event()

    def producer(k):
        for i in range(n):
            q.put(f"p{k}({i})")

    def consumer():
        while len(seen) < n * senders:
            batch = q.take(timeout=5)
            if batch is None:
                break
            seen.extend(batch)
        done.set()

    c = threading.Thread(target=consumer)
    c.start()
    ps = [threading.Thread(target=producer, args=(k,)) for k in range(senders)]
    for p in ps:
        p.start()
    for p in ps:
        p.join()
    assert done.wait(10)
    assert len(seen) == n * senders
    for k in range(senders):
        assert [s for s in seen if s.startswith(f"p{k}(")] == [f"p{k}({i})" for i in range(n)]


# -- the inbox ---------------------------------------------------------------------------------------

def test_inbox_takes_broadcast_and_own_name_only():
    warnings, debug = [], []
    box = Inbox("0", ["user"], warnings.append, debug.append)
    assert box.put("<m1,user,tell,BROADCAST,dockStation(post5)>")
    assert box.put("<m2,user,achieve,0,collectAndDeliverMail(post1,post4)>")
    assert not box.put("<m3,user,tell,robot2,dockStation(post1)>")
    assert [str(m.content) for m in box.drain()] == ["dockStation(post5)", "collectAndDeliverMail(post1,post4)"]
    assert box.drain() == []
    assert warnings == [] and "robot2" in debug[0]


def test_inbox_drops_untrusted_sender_with_a_warning_naming_it():
    warnings = []
    box = Inbox("0", ["user", "admin"], warnings.append)
    assert not box.put("<m1,mallory,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>")
    assert box.put("<m2,admin,tell,BROADCAST,dockStation(post5)>")
    assert len(warnings) == 1 and "'mallory'" in warnings[0]
    assert [m.sender for m in box.drain()] == ["admin"]


def test_inbox_drops_malformed_strings_with_a_warning():
    warnings = []
    box = Inbox("0", ["user"], warnings.append)
    for bad in ["hello", "<m1,user,tell>", "<m1,user,tell,BROADCAST,dock(>"]:
        assert not box.put(bad)
    assert len(warnings) == 3 and all("malformed" in w for w in warnings)
    assert box.drain() == [] and box.dropped == 3


# -- the loop ------------------------------------------------------------------------------------

def test_action_is_published_in_its_cycle_and_reported_successful(tmp_path):
    loop, q, actions, _, _ = make(tmp_path, "+go(N) <- act(N); act(N+1).\n")
    q.put("go(1)")
    r1 = loop.step(timeout=1)
    assert actions == ["act(1)"] and r1.cycle == 1 and r1.actions == ("act(1)",)
    # the second deed runs only if act(1) was reported successful
    q.put("go(1)")
    loop.step(timeout=1)
    assert actions == ["act(1)", "act(2)"]


def test_cycle_percepts_are_the_literals_of_all_messages_since_the_last_cycle(tmp_path):
    loop, q, _, _, _ = make(tmp_path, "")
    q.put("line(center) postPoint(post1,unknown)")
    q.put("battery(ok)")
    r = loop.step(timeout=1)
    assert r.percepts == ("line(center)", "postPoint(post1,unknown)", "battery(ok)") and r.messages == 2
    assert {str(b) for b in loop.agent.beliefs()} >= {"battery(ok)[source(percept)]", "line(center)[source(percept)]"}
    # the battery translator did not publish since: SAVI no longer perceives the battery
    q.put("line(left)")
    loop.step(timeout=1)
    assert {str(b) for b in loop.agent.beliefs()} == {"line(left)[source(percept)]"}


def test_spaces_inside_arguments_are_one_percept_as_the_nodes_mean_it(tmp_path):
    loop, q, actions, _, _ = make(tmp_path, "+postPoint(C, P) <- at(C, P).\n")
    q.put('line(center) postPoint(post3, post2) say("a b, (c)")')
    r = loop.step(timeout=1)
    assert r.percepts == ("line(center)", "postPoint(post3,post2)", 'say("a b, (c)")')
    assert actions == ["at(post3,post2)"]


@pytest.mark.parametrize("bad, why", [("line(center", "does not parse"), ("direction(X,left)", "the variable X"),
                                      ("line(center)battery(ok)", "separated by whitespace")])
def test_a_malformed_perception_message_is_refused_whole_with_one_warning(tmp_path, bad, why):
    loop, q, _, _, warnings = make(tmp_path, "")
    for _ in range(3):
        q.put(bad)
        q.put("battery(ok)")
        r = loop.step(timeout=1)
        assert r.percepts == ("battery(ok)",) and r.messages == 2
    assert len(warnings) == 1 and why in warnings[0] and repr(bad) in warnings[0]
    assert loop.reader.refused == 3


def test_messages_are_published_on_the_outbox(tmp_path):
    loop, q, _, outbox, _ = make(tmp_path, "+!hello(X) <- .broadcast(tell, hi(X)); .send(user, tell, done(X)).\n")
    loop.agent.arch.inbox.put("<m1,user,achieve,BROADCAST,hello(7)>")
    reports = []
    for _ in range(3):
        q.put("")
        reports.append(loop.step(timeout=1))
    assert reports[0].mail == ("<m1,user,achieve,BROADCAST,hello(7)>",) and reports[1].mail == ()
    assert outbox == ["<mid1,0,tell,BROADCAST,hi(7)>", "<mid2,0,tell,user,done(7)>"]
    assert [r.sent for r in reports] == [("<mid1,0,tell,BROADCAST,hi(7)>",), ("<mid2,0,tell,user,done(7)>",), ()]


def test_untrusted_achieve_changes_nothing(tmp_path):
    loop, q, actions, _, warnings = make(tmp_path, "+!move <- drive(forward).\n")
    loop.agent.arch.inbox.put("<m1,stranger,achieve,BROADCAST,move>")
    for _ in range(3):
        q.put("")
        loop.step(timeout=1)
    assert actions == [] and loop.agent.intentions() == [] and "'stranger'" in warnings[0]


def test_cycle_length_is_reported_in_milliseconds(tmp_path):
    loop, q, _, _, _ = make(tmp_path, "")
    ticks = iter([10.0, 10.0025])
    loop.clock = lambda: next(ticks)
    q.put("a(1)")
    assert loop.step(timeout=1).ms == pytest.approx(2.5)


def test_on_cycle_sees_every_report_and_run_stops_when_closed(tmp_path):
    loop, q, _, _, _ = make(tmp_path, "")
    reports = []
    loop.on_cycle = reports.append
    for i in range(5):
        q.put(f"a({i})")
    result = {}
    th = threading.Thread(target=lambda: result.update(cycles=loop.run()), daemon=True)
    th.start()
    # closed once the loop has made its cycle and waits for more (not on a timer that a slow start
    # could beat, closing the queue before the first cycle)
    wait_for(lambda: reports and q._cond._waiters, 10, period=0.005)
    assert reports and q._cond._waiters, "the loop never blocked after its cycle"
    q.close()
    th.join(10)
    assert not th.is_alive() and result["cycles"] == 1
    assert reports[0].percepts == tuple(f"a({i})" for i in range(5))


def test_bad_program_raises_with_file_line_column(tmp_path):
    with pytest.raises(AslSyntaxError) as err:
        make(tmp_path, "+!g <- ok.\n+!h <- a(.\n")
    assert str(err.value).startswith(f"{tmp_path / 'prog.asl'}:2:")


def test_savi_leaves_a_second_trigger_of_one_batch_for_the_next_perception(tmp_path):
    loop, q, actions, _, _ = make(tmp_path, "+go(N) <- act(N).\n")
    loop.keep_up = False
    q.put("go(1)")
    q.put("go(2)")
    loop.step(timeout=1)
    # Jason takes percepts of one batch in its HashSet's order: go(2) before go(1) (jason_debug)
    assert actions == ["act(2)"]
    assert loop.step(timeout=0.1) is None and actions == ["act(2)"]  # waits: nothing perceived
    q.put("go(2)")
    loop.step(timeout=1)
    assert actions == ["act(2)", "act(1)"]


def test_keep_up_answers_every_trigger_of_one_batch_without_a_new_perception(tmp_path):
    loop, q, actions, _, _ = make(tmp_path, "+go(N) <- act(N).\n")
    q.put("go(1) go(2) go(3)")
    reports = [loop.step(timeout=1)]
    while loop.backlog():
        reports.append(loop.step(timeout=1))
    # in the order Jason adds one cycle's percepts (its hash order: jasonpy.semantics.java_order)
    assert sorted(actions) == ["act(1)", "act(2)", "act(3)"] and len(reports) == 3
    # the extra cycles perceived nothing and did not update the beliefs (Jason's null percepts)
    assert [r.messages for r in reports] == [1, 0, 0] and reports[1].oldest_age_ms is None
    assert {str(b) for b in loop.agent.beliefs()} == {"go(1)[source(percept)]", "go(2)[source(percept)]",
                                                       "go(3)[source(percept)]"}
    assert loop.step(timeout=0.1) is None  # then it waits for perceptions again


def test_keep_up_does_not_cycle_on_the_agents_own_subgoals(tmp_path):
    # a recursive goal is an internal event: the loop still waits for the next perception
    loop, q, actions, _, _ = make(tmp_path, "+go <- !loop.\n+!loop <- act; !loop.\n")
    q.put("go")
    loop.step(timeout=1)
    assert not loop.backlog() and loop.agent.C.E  # the !loop event waits, internal
    assert loop.step(timeout=0.1) is None


def test_keep_up_takes_every_queued_inbox_message_one_per_cycle(tmp_path):
    loop, q, actions, _, _ = make(tmp_path, "+!go(N)[source(user)] <- act(N).\n")
    for n in (1, 2, 3):
        loop.arch.inbox.put(f"<mid{n},user,achieve,0,go({n})>")
    q.put("")
    loop.step(timeout=1)
    while loop.backlog() or loop.agent.C.I:
        loop.step(timeout=1)
    assert actions == ["act(1)", "act(2)", "act(3)"]


def test_cycle_while_busy_runs_on_without_perceptions_until_idle(tmp_path):
    loop, q, actions, _, _ = make(tmp_path, "+go(N) <- act(N); act(N+10).\n")
    loop.cycle_while_busy = True
    q.put("go(1) go(2)")
    reports = []
    while True:
        r = loop.step(timeout=0.1)
        if r is None:
            break
        reports.append(r)
    assert sorted(actions) == ["act(1)", "act(11)", "act(12)", "act(2)"]
    assert reports[0].percepts == ("go(1)", "go(2)")
    assert all(r.percepts == () and r.messages == 0 for r in reports[1:])
    # the percepts were not cleared by the extra cycles (no belief update, not an empty one)
    assert {str(b) for b in loop.agent.beliefs()} == {"go(1)[source(percept)]", "go(2)[source(percept)]"}


def test_latched_perceptions_give_every_publishers_newest_fresh_message():
    from mailbot_agent.savi import LatchedPerceptions
    now = [0.0]
    q = LatchedPerceptions(max_age=0.25, clock=lambda: now[0])
    q.put("line(center) postPoint(post1,unknown)", "/sensor_node")
    q.put("battery(ok)", "/battery_translator")
    assert q.take() == ["line(center) postPoint(post1,unknown)", "battery(ok)"]
    now[0] = 0.1
    q.put("battery(low)", "/battery_translator")             # only the battery spoke since
    assert q.take() == ["line(center) postPoint(post1,unknown)", "battery(low)"]   # the line is still seen
    now[0] = 0.2
    q.put("line(center)", "/sensor_node")                    # the post is behind: the newest replaces it
    assert q.take() == ["line(center)", "battery(low)"]
    now[0] = 0.5
    q.put("direction(post2,forward)", "/navigator")          # the others went quiet: too old to perceive
    assert q.take() == ["direction(post2,forward)"]
    assert q.take(timeout=0.01) is None                      # nothing new: it waits (here, times out)
    q.close()
    assert q.take() is None


def test_latched_perceptions_refuse_a_useless_age():
    from mailbot_agent.savi import LatchedPerceptions
    with pytest.raises(ValueError, match="max_age"):
        LatchedPerceptions(max_age=0.0)


# -- whether the agent keeps up: arrivals per cycle and how long the first one waited ----------------

def test_take_batch_counts_arrivals_and_the_wait_of_the_oldest():
    now = [10.0]
    q = PerceptionQueue(clock=lambda: now[0])
    q.put("a(1)")
    now[0] = 10.03
    q.put("b(1)")
    now[0] = 10.05
    b = q.take_batch()
    assert b.texts == ["a(1)", "b(1)"] and b.arrived == 2 and b.oldest_age == pytest.approx(0.05)
    q.put("c(1)")
    b = q.take_batch()
    assert b.arrived == 1 and b.oldest_age == pytest.approx(0.0)


def test_latched_batch_counts_only_what_arrived_since_the_last_take():
    from mailbot_agent.savi import LatchedPerceptions
    now = [0.0]
    q = LatchedPerceptions(max_age=0.25, clock=lambda: now[0])
    q.put("line(center)", "/sensor_node")
    q.put("battery(ok)", "/battery_translator")
    q.take_batch()
    now[0] = 0.1
    q.put("battery(low)", "/battery_translator")
    now[0] = 0.12
    b = q.take_batch()
    # both are perceived (the line is latched), but one message arrived, 20 ms before the take
    assert b.texts == ["line(center)", "battery(low)"] and b.arrived == 1
    assert b.oldest_age == pytest.approx(0.02)


def test_cycle_report_says_how_many_messages_arrived_and_how_long_the_first_waited(tmp_path):
    path = tmp_path / "prog.asl"
    path.write_text("")
    now = [5.0]
    q = PerceptionQueue(clock=lambda: now[0])
    loop = SaviLoop(build_agent(path, "0", ("user",), [].append, [].append), q)
    q.put("a(1)")
    now[0] = 5.25
    q.put("a(2)")
    now[0] = 5.5
    q.put("a(3)")
    r = loop.step(timeout=1)
    assert r.arrived == 3 and r.messages == 3 and r.oldest_age_ms == pytest.approx(500.0)


def test_performance_message_is_json_with_the_perception_fields(tmp_path):
    import json
    from mailbot_agent.savi import performance_message
    loop, q, _, _, _ = make(tmp_path, "+go(N) <- act(N); act(N+10).\n")
    loop.cycle_while_busy = True
    q.put("go(1)")
    first = json.loads(performance_message(loop.step(timeout=1)))
    assert first["perceptions"] == 1 and first["oldest_age_ms"] >= 0.0 and first["ms"] >= 0.0
    # a cycle_while_busy cycle took no perception: nothing waited, and it says so (null, not 0)
    busy = json.loads(performance_message(loop.step(timeout=1)))
    assert busy["perceptions"] == 0 and busy["oldest_age_ms"] is None


# -- cycles run in the perception's own thread (offer) ----------------------------------------------

def test_offer_runs_the_due_cycle_in_the_calling_thread(tmp_path):
    loop, q, actions, _, _ = make(tmp_path, "+go(N) <- act(N).\n")
    where = []
    loop.arch.publish_action = lambda a: (actions.append(a), where.append(threading.current_thread()))
    q.put("go(1)")
    report = loop.offer()
    assert actions == ["act(1)"] and where == [threading.current_thread()]
    assert report is not None and report.messages == 1 and len(q) == 0
    assert loop.offer() is None            # nothing queued: no cycle
    assert loop.agent.cycle == 1


def test_offer_leaves_the_perception_to_the_loop_while_a_cycle_runs(tmp_path):
    loop, q, actions, _, _ = make(tmp_path, "+go(N) <- act(N).\n")
    q.put("go(1)")
    with loop._cycling:                    # the loop's thread is in a cycle
        assert loop.offer() is None and len(q) == 1 and actions == []
    assert loop.step(timeout=1) is not None and actions == ["act(1)"]


def test_offer_hands_a_keep_up_cycle_back_to_the_waiting_loop(tmp_path):
    loop, q, actions, _, _ = make(tmp_path, "+go(N) <- act(N).\n")
    reports = []
    runner = threading.Thread(target=lambda: reports.extend(r for r in iter(lambda: loop.step(timeout=2), None)))
    q.put("go(1) go(2)")
    assert loop.offer() is not None and len(actions) == 1   # one event per cycle, as Jason
    runner.start()                          # the loop was woken for the second, without a perception
    assert wait_for(lambda: len(actions) == 2, 5)
    q.close()
    runner.join(5)
    assert sorted(actions) == ["act(1)", "act(2)"] and [r.messages for r in reports] == [0]


def test_offered_and_looped_cycles_never_overlap_and_lose_nothing(tmp_path):
    loop, q, actions, _, _ = make(tmp_path, "+go(N) <- act(N).\n")
    inside, overlaps = [0], []
    cycle = loop.agent.reasoning_cycle

    def guarded():
        inside[0] += 1
        overlaps.append(inside[0] > 1)
        time.sleep(0.0005)
        cycle()
        inside[0] -= 1
    loop.agent.reasoning_cycle = guarded
    runner = threading.Thread(target=loop.run)
    runner.start()

    def send(base):
        for n in range(base, base + 100):
            q.put(f"go({n})")
            loop.offer()
    senders = [threading.Thread(target=send, args=(b,)) for b in (0, 1000)]
    for s in senders:
        s.start()
    for s in senders:
        s.join()
    assert wait_for(lambda: len(actions) == 200, 10)
    q.close()
    runner.join(5)
    assert not any(overlaps) and sorted(actions) == sorted(f"act({n})" for b in (0, 1000) for n in range(b, b + 100))


def test_offer_leaves_cycles_to_the_loop_while_they_are_slow(tmp_path):
    # a cycle in a subscriber's thread would keep that publisher's next messages out of the batch
    loop, q, actions, _, _ = make(tmp_path, "+go(N) <- act(N).\n")
    ticks = iter(range(0, 1000, 5))                        # a clock on which every cycle takes 5 ms
    loop.clock = lambda: next(ticks) / 1000.0
    q.put("go(1)")
    assert loop.offer() is not None and loop._last_ms == 5.0
    q.put("go(2)")
    assert loop.offer() is None and len(q) == 1           # slow: left queued for the loop's batch
    loop.clock = time.perf_counter
    assert loop.step(timeout=1) is not None and loop.offer_max_ms >= loop._last_ms
    q.put("go(3)")
    assert loop.offer() is not None and actions == ["act(1)", "act(2)", "act(3)"]


def test_wait_is_timed_on_the_clock_the_agent_is_built_with(tmp_path):
    # lockstep runs the agent under the simulated clock: a .wait(1000) ends after one second of it,
    # however long (wall clock) the cycles in between took
    path = tmp_path / "prog.asl"
    path.write_text("!go.\n+!go <- .wait(1000); act(done).\n")
    now = [0.0]
    actions = []
    agent = build_agent(path, "0", ("user",), actions.append, [].append, clock=lambda: now[0])
    loop = SaviLoop(agent, PerceptionQueue(lambda: now[0]))
    done_at = None
    for k in range(1, 30):
        now[0] = round(k * 0.1, 9)
        loop.cycle(["tick(1)"])       # the first cycle starts the wait (at 0.1)
        if actions and done_at is None:
            done_at = now[0]
    assert actions == ["act(done)"] and done_at == 1.1
