#!/usr/bin/env python3
"""mailbot_service speed (issue 15): one assignment decision with 10,000 queued requests and 20
robots, and committed state changes per second with synchronous commit (WAL, synchronous=FULL).

Both on a file on the repository's disk (.ros_home/bench), not /tmp, which may be a RAM disk where
an fsync costs nothing. A decision is `Dispatcher.decide_once`: the head of the queue, the A* trip
cost of each of the 20 idle robots, the battery check, and the commit of the assignment.
"""
from __future__ import annotations

import random
import shutil
import sqlite3
import statistics
import sys
import time
from pathlib import Path

from mailbot_perception.maps import load_map, maps_dir
from mailbot_service.dispatch import Config, Dispatcher
from mailbot_service.model import Priority, State
from mailbot_service.store import RequestStore

from _report import Scorecard

HERE = Path(__file__).resolve().parent
QUEUED, ROBOTS, DECISIONS, COMMITS = 10_000, 20, 1_000, 2_000


def _bench_dir() -> Path:
    d = HERE.parent / ".ros_home" / "bench" / "service"
    shutil.rmtree(d, ignore_errors=True)
    d.mkdir(parents=True)
    return d


def _fill(db: Path, posts, rng: random.Random) -> None:
    """10,000 queued requests, written through the store's own schema in one transaction (setup only)."""
    RequestStore(db).close()
    con = sqlite3.connect(db)
    rows = []
    for i in range(QUEUED):
        s, r = rng.sample(posts, 2)
        rows.append((s, r, "bench", "urgent" if rng.random() < 0.1 else "normal", float(i), float(i), "queued"))
    con.executemany("INSERT INTO requests (sender, receiver, requester, priority, created, updated, state) "
                    "VALUES (?, ?, ?, ?, ?, ?, ?)", rows)
    con.executemany("INSERT INTO history (request_id, seq, at, state, reason) VALUES (?, 0, ?, 'queued', 'bench')",
                    [(i + 1, float(i)) for i in range(QUEUED)])
    con.commit()
    con.close()


def decision_times(db: Path) -> list:
    world = load_map(maps_dir() / "tunnels.yaml")
    rng = random.Random(15)
    posts = sorted(world.posts)
    _fill(db, posts, rng)
    names = [f"mailbot{i + 1}" for i in range(ROBOTS)]
    d = Dispatcher(RequestStore(db), world, names, Config(drain_per_cost=0.005), now=0.0)
    assert d.queued() == QUEUED, d.queued()
    for name in names:
        d.robots[name].request = -1   # busy (no request): the decisions below are made one at a time
        d.robot_seen(name, 0.0, post=rng.choice(posts), battery=rng.uniform(0.6, 1.0))
    times = []
    for i in range(DECISIONS):
        robot = d.robots[names[i % ROBOTS]]
        for other in d.robots.values():   # all 20 idle: every decision weighs the whole fleet
            other.request = None
        t0 = time.perf_counter()
        sends = d.decide_once(float(i))
        times.append(time.perf_counter() - t0)
        assert sends, "a decision must assign"
        for r in d.robots.values():
            if r.request is not None and r.request > 0:
                req = d.open[r.request]
                r.post = req.receiver          # it will be where it delivered
                r.request = -1
    assert d.queued() == QUEUED - DECISIONS
    d.store.close()
    return times


def commits_per_second(db: Path) -> float:
    store = RequestStore(db)
    reqs = [store.add("t00", "t46", "bench", Priority.NORMAL, 0.0) for _ in range(COMMITS // 4)]
    t0 = time.perf_counter()
    n = 0
    for path in ((State.ASSIGNED, {"robot": "mailbot1", "attempts": 1}), (State.COLLECTING, {}),
                 (State.CARRYING, {}), (State.DELIVERED, {})):
        state, changes = path
        for i, r in enumerate(reqs):
            reqs[i] = r.moved(state, "bench", 1.0, **changes)
            store.save(reqs[i])
            n += 1
    elapsed = time.perf_counter() - t0
    store.close()
    return n / elapsed


def main() -> int:
    card = Scorecard()
    base = _bench_dir()
    times = decision_times(base / "decisions.db")
    p99 = statistics.quantiles(times, n=100)[98] * 1000
    card.at_most("dispatch_decision_p99_ms", p99, 10.0, fmt="{:.2f}", target_fmt="{:.0f}",
                 detail=f"{QUEUED} queued, {ROBOTS} robots, tunnels map, commit included; "
                        f"median {statistics.median(times) * 1000:.2f} ms")
    rate = commits_per_second(base / "commits.db")
    card.at_least("committed_state_changes_per_s", rate, 500, fmt="{:.0f}",
                  detail="WAL, synchronous=FULL, one transaction per change")
    shutil.rmtree(base, ignore_errors=True)
    return card.exit_code()


if __name__ == "__main__":
    sys.exit(main())
