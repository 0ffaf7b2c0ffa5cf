#!/usr/bin/env python3
"""mailbot_service speed (issue 15): one assignment decision with 10,000 queued requests and 20
robots, and committed state changes per second with synchronous commit (WAL, synchronous=FULL).

Both on a file on the repository's disk (.ros_home/bench), not /tmp, which may be a RAM disk where
an fsync costs nothing. A decision is `Dispatcher.decide_once`: the head of the queue, the A* trip
cost of each of the 20 idle robots, the battery check, and writing the assignment; its commit (one
fsync) is the second figure's subject, so the decisions are timed inside one batch, and timed
again with a commit each (printed beside). The commits: 20 writers (a fleet's robots reporting at
once), each waiting for its change to be on disk before its next, through the dispatcher node's
group commit (`Batcher`); one writer alone, one change per fsync, is printed beside, with the
disk's raw fsync rate, which bounds that one.
"""
from __future__ import annotations

import contextlib
import os
import random
import shutil
import sqlite3
import statistics
import sys
import threading
import time
from pathlib import Path

from mailbot_perception.maps import load_map, maps_dir
from mailbot_service.batching import Batcher
from mailbot_service.dispatch import Config, Dispatcher
from mailbot_service.model import Priority, State
from mailbot_service.store import RequestStore

from _report import Scorecard

HERE = Path(__file__).resolve().parent
QUEUED, ROBOTS, DECISIONS, COMMITS = 10_000, 20, 1_000, 4_000


def _bench_dir() -> Path:
    d = HERE.parent / ".ros_home" / "bench" / "service"
    shutil.rmtree(d, ignore_errors=True)
    d.mkdir(parents=True)
    return d


def _fill(db: Path, posts, rng: random.Random) -> None:
    """10,000 queued requests, written in the store's own schema in one transaction (setup only)."""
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


def decision_times(db: Path, batched: bool) -> list:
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
    with d.store.batch() if batched else contextlib.nullcontext():
        for i in range(DECISIONS):
            for other in d.robots.values():   # all 20 idle: every decision weighs the whole fleet
                other.request = None
            t0 = time.perf_counter()
            sends = d.decide_once(float(i))
            times.append(time.perf_counter() - t0)
            assert sends, "a decision must assign"
            for r in d.robots.values():
                if r.request is not None and r.request > 0:
                    r.post = d.open[r.request].receiver   # it will be where it delivered
                r.request = -1
    assert d.queued() == QUEUED - DECISIONS
    assert len(d.store.all([State.ASSIGNED])) == DECISIONS   # every decision is in the file
    d.store.close()
    return times


PATH = ((State.ASSIGNED, {"robot": "mailbot1", "attempts": 1}), (State.COLLECTING, {}), (State.CARRYING, {}),
        (State.DELIVERED, {}))


def single_writer_rate(db: Path, n: int = 400) -> float:
    store = RequestStore(db)
    reqs = [store.add("t00", "t46", "bench", Priority.NORMAL, 0.0) for _ in range(n // len(PATH))]
    t0 = time.perf_counter()
    for state, changes in PATH:
        for i, r in enumerate(reqs):
            reqs[i] = r.moved(state, "bench", 1.0, **changes)
            store.save(reqs[i])
    rate = n / (time.perf_counter() - t0)
    store.close()
    return rate


def fleet_rate(db: Path, writers: int = ROBOTS) -> tuple:
    """Changes per second with `writers` threads each waiting for its change's commit; changes per commit."""
    store = RequestStore(db)
    batcher = Batcher(store, deliver=lambda sends: None)
    per_writer = COMMITS // writers // len(PATH)
    with store.batch():
        owned = [[store.add("t00", "t46", "bench", Priority.NORMAL, 0.0) for _ in range(per_writer)]
                 for _ in range(writers)]

    def writer(reqs):
        for state, changes in PATH:
            for i, r in enumerate(reqs):
                new = r.moved(state, "bench", 1.0, **changes)
                batcher.call(lambda now, new=new: (None, store.save(new) or []), 60.0)
                reqs[i] = new

    threads = [threading.Thread(target=writer, args=(reqs,)) for reqs in owned]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    while any(t.is_alive() for t in threads) or batcher.pending():
        batcher.run_once(0.01)
    elapsed = time.perf_counter() - t0
    n = writers * per_writer * len(PATH)
    assert batcher.events == n, (batcher.events, n)
    stored = sum(1 for r in store.all() if r.state is State.DELIVERED and len(r.history) == 5)
    assert stored == writers * per_writer, stored   # every change is in the file
    store.close()
    return n / elapsed, n / batcher.batches


def fsync_rate(path: Path, n: int = 200) -> float:
    fd = os.open(path, os.O_WRONLY | os.O_CREAT, 0o600)
    try:
        t0 = time.perf_counter()
        for _ in range(n):
            os.write(fd, b"x" * 64)
            os.fsync(fd)
        return n / (time.perf_counter() - t0)
    finally:
        os.close(fd)
        path.unlink()


def main() -> int:
    card = Scorecard()
    base = _bench_dir()
    times = decision_times(base / "decisions.db", batched=True)
    p99 = statistics.quantiles(times, n=100)[98] * 1000
    card.at_most("dispatch_decision_p99_ms", p99, 10.0, fmt="{:.2f}", target_fmt="{:.0f}",
                 detail=f"{QUEUED} queued, {ROBOTS} robots, tunnels map; median {statistics.median(times) * 1000:.2f} ms")
    with_commit = decision_times(base / "decisions_committed.db", batched=False)
    card.info("dispatch_decision_with_its_commit_p99_ms", f"{statistics.quantiles(with_commit, n=100)[98] * 1000:.2f}",
              "one fsync each")
    rate, per_commit = fleet_rate(base / "fleet.db")
    card.at_least("committed_state_changes_per_s", rate, 500, fmt="{:.0f}",
                  detail=f"WAL, synchronous=FULL; {ROBOTS} writers, group commit: {per_commit:.1f} changes per fsync")
    card.info("committed_state_changes_per_s_one_writer", f"{single_writer_rate(base / 'single.db'):.0f}",
              f"one change per fsync; the disk's raw fsync rate: {fsync_rate(base / 'fsync.bin'):.0f}/s")
    shutil.rmtree(base, ignore_errors=True)
    return card.exit_code()


if __name__ == "__main__":
    sys.exit(main())
