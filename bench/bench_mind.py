#!/usr/bin/env python3
"""Benchmark of the mind inspector (issue 14, section 4): its cost to the reasoner's cycles at the default rate.

The Figure 6 mission (asl/mailbot.asl, battery low on the way, maps/analogue.yaml's toy world) runs
through the reasoner node's own core (mailbot_agent.savi.SaviLoop), one cycle per perception line
every 0.1 s of simulated time: the sensor node's 10 Hz alone, the fewest cycles (so the highest
share) a mind published at 2 Hz can be spread over; the robot's three perception publishers give
two to three times as many. Measured:

* mind_cost_pct_of_cycle_time: what the mind adds to the reasoning thread (the lock around each
  cycle, the throttle's test after it), timed where it runs, against the cycles' own time; the
  median over BENCH_MIND_RUNS missions (the machine's other load moves both alike);
* the publisher thread's work per message (capture, render, diff, JSON), reported beside it with
  the whole mind's CPU as a share of the cycles' (that thread runs while the reasoner waits for its
  perceptions, and holds the cycle lock only for the capture);
* what a bag of the mission's ~mind holds at the default rate, diffs against whole minds.
"""
from __future__ import annotations

import gc
import json
import os
import statistics
import sys
import time
import timeit
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import Scorecard  # noqa: E402

from mailbot_agent.mind import DEFAULT_KEYFRAME_EVERY, DEFAULT_RATE_HZ, MindPublisher  # noqa: E402
from mailbot_agent.savi import PerceptionQueue, SaviLoop, build_agent  # noqa: E402
from mailbot_perception.maps import load_map  # noqa: E402
from mailbot_testing.toy_world import ToyWorld  # noqa: E402

RUNS = int(os.environ.get("BENCH_MIND_RUNS", "15"))
PERIOD_S = 0.1
MISSION = ["<m1,user,tell,BROADCAST,dockStation(post5)>",
           "<m2,user,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>"]
DONE = "mailUpdate(missionComplete,post1,post4)"


class SimClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def mission(with_mind: bool):
    """One Figure 6 mission; (cycle times s, after_cycle times s, captures, cycles)."""
    world = ToyWorld(load_map(REPO / "maps" / "analogue.yaml"), "post1", battery=0.35)
    outbox = []
    acted = []
    agent = build_agent(REPO / "asl" / "mailbot.asl", "0", ["user"], acted.append, outbox.append)
    loop = SaviLoop(agent, PerceptionQueue())
    for m in MISSION:
        agent.arch.inbox.put(m)
    clock = SimClock()
    pub = MindPublisher(agent, DEFAULT_RATE_HZ, DEFAULT_KEYFRAME_EVERY, clock=clock) if with_mind else None
    cycle_s, mind_s, captures = [], [], []
    perf = time.perf_counter
    gc.disable()
    try:
        for _ in range(3000):
            clock.t += PERIOD_S
            line = [" ".join(world.percepts())]
            before = len(acted)
            t0 = perf()
            loop.cycle(line)
            t1 = perf()
            if pub is not None:
                due = pub.after_cycle()
                mind_s.append(perf() - t1)
                if due:            # the publisher thread's part, taken here between the same cycles
                    captures.append(pub.capture_now())
            cycle_s.append(t1 - t0)
            for action in acted[before:]:
                world.act(action)
            world.tick()
            if any(DONE in m for m in outbox[-3:]):
                break
    finally:
        gc.enable()
    if not any(DONE in m for m in outbox):
        raise RuntimeError("the mission did not complete")
    return cycle_s, mind_s, captures, pub


def publisher_us_per_message(runs: int):
    """The publisher thread's time per message, as it runs in the node: capture then encode, with
    the renderer's cache warm from the messages before (each mission's own publisher)."""
    out = []
    for _ in range(runs):
        world = ToyWorld(load_map(REPO / "maps" / "analogue.yaml"), "post1", battery=0.35)
        acted, outbox = [], []
        agent = build_agent(REPO / "asl" / "mailbot.asl", "0", ["user"], acted.append, outbox.append)
        loop = SaviLoop(agent, PerceptionQueue())
        for m in MISSION:
            agent.arch.inbox.put(m)
        clock = SimClock()
        pub = MindPublisher(agent, DEFAULT_RATE_HZ, DEFAULT_KEYFRAME_EVERY, clock=clock)
        spent = []
        for _ in range(3000):
            clock.t += PERIOD_S
            before = len(acted)
            loop.cycle([" ".join(world.percepts())])
            if pub.after_cycle():
                t0 = time.perf_counter()
                pub.encode(pub.capture_now())
                spent.append(time.perf_counter() - t0)
            for action in acted[before:]:
                world.act(action)
            world.tick()
            if any(DONE in m for m in outbox[-3:]):
                break
        out.append(statistics.median(spent) * 1e6)
    return out


def lock_overhead_s() -> float:
    """What the lock around each cycle costs (the fastest of several timings: no other load in it)."""
    import threading
    lock = threading.Lock()

    def guarded():
        with lock:
            pass

    def bare():
        pass
    n = 100000
    best = min(timeit.timeit(guarded, number=n) - timeit.timeit(bare, number=n) for _ in range(5))
    return max(0.0, best / n)


def main() -> int:
    card = Scorecard()
    mission(True)                        # warm-up: imports, parser and percept caches
    lock_s = lock_overhead_s()
    shares, cycles_us = [], []
    last = None
    for _ in range(RUNS):
        c, m, caps, pub = mission(True)
        # the cycles' times include the lock: its cost moves from them to the mind's side
        mind_s = sum(m) + lock_s * len(c)
        shares.append(100.0 * mind_s / (sum(c) - lock_s * len(c)))
        cycles_us.append(statistics.mean(c) * 1e6)
        last = (c, m, caps, pub)
    c, m, caps, pub = last
    cost = statistics.median(shares)
    card.at_most("mind_cost_pct_of_cycle_time", cost, 5.0, fmt="{:.1f}", target_fmt="{:g}",
                 detail=f"on the reasoning thread at {DEFAULT_RATE_HZ:g} Hz: lock {lock_s * 1e6:.2f} us a cycle, "
                        f"the throttle's test after it; cycle {statistics.median(cycles_us):.1f} us; "
                        f"median of {RUNS} missions of {len(c)} cycles at {1 / PERIOD_S:g} Hz "
                        f"(runs {min(shares):.1f}-{max(shares):.1f})")
    # the publisher thread's share: render, diff and JSON of each capture
    encode_us = statistics.median(publisher_us_per_message(RUNS))
    texts = [pub.encode(cap) for cap in caps]
    total = 100.0 * (sum(m) + lock_s * len(c) + encode_us * 1e-6 * len(caps)) / sum(c)
    card.info("mind_publisher_us_per_message", f"{encode_us:.0f}",
              "capture, render, diff, JSON: on the publisher thread, between cycles")
    card.info("mind_total_cpu_pct_of_cycle_time", f"{total:.1f}",
              f"both threads, {len(caps)} messages over {len(c)} cycles at {1 / PERIOD_S:g} Hz: the CPU of a "
              f"mind at {DEFAULT_RATE_HZ:g} Hz next to a reasoner this cheap")
    parsed = [json.loads(t) for t in texts]
    bag = sum(len(t) for t in texts)
    whole = sum(len(json.dumps(pub.reader.render(cap))) for cap in caps)
    minutes = len(c) * PERIOD_S / 60.0
    card.at_most("mind_bag_bytes_vs_whole_minds_pct", 100.0 * bag / whole, 50.0, fmt="{:.0f}", target_fmt="{:g}",
                 detail=f"{bag} B of ~mind for the mission ({bag / minutes / 1024:.1f} KiB per minute, "
                        f"{sum(p['keyframe'] for p in parsed)} keyframes in {len(parsed)} messages), "
                        f"{whole} B as whole minds")
    return card.exit_code()


if __name__ == "__main__":
    sys.exit(main())
