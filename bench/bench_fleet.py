#!/usr/bin/env python3
"""Fleet trials (issue 15) through the lockstep runner: 3 robots, 30 requests, the tunnels map, 20
seeds (mailbot_sim.fleet_lockstep: each robot's node cores and the dispatcher's core under one
simulated clock). Each seed's requests are served twice, by the dispatcher's least-cost choice and
by a first-idle-robot baseline (the robot idle longest that covers the trip), both under the traffic
manager (each run its own core shared by its robots, through the navigator node's TrafficGate), and
the figures, each beside its target, are: every request delivered exactly once (both policies),
zero robot-to-robot collisions, zero moves onto a post not asked for, zero deadlocks left unbroken (and none detected but not broken),
no request left unfinished, and the mean wait from request to pick-up at least 20 % below the
baseline's (both printed).

    python3 bench/bench_fleet.py [--seeds 20] [--robots 3] [--requests 30] [--gap 90] [--jobs N]
        [--no-traffic]
    make bench BENCH=bench_fleet

Several minutes of CPU per seed: `--jobs` runs seeds in parallel (default: the cores).
`--no-traffic` runs the robots unguarded on the single-lane tapes (collisions are then counted).
"""
from __future__ import annotations

import argparse
import multiprocessing
import statistics
import sys
import time
from pathlib import Path

from mailbot_sim.fleet_lockstep import TUNNELS, trial_pair

from _report import Scorecard


def _one(args):
    seed, robots, requests, map_path, gap, traffic = args
    t0, cpu0 = time.perf_counter(), time.process_time()
    least, first = trial_pair(seed, robots, requests, Path(map_path), mean_gap_s=gap, traffic=traffic)
    return seed, least, first, time.perf_counter() - t0, time.process_time() - cpu0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--only", type=int, nargs="+", metavar="SEED", help="these seeds instead of 0..SEEDS-1")
    p.add_argument("--robots", type=int, default=3)
    p.add_argument("--requests", type=int, default=30)
    p.add_argument("--map", type=Path, default=TUNNELS)
    p.add_argument("--gap", type=float, default=90.0, help="mean s between requests (trial_pair's mean_gap_s)")
    p.add_argument("--jobs", type=int, default=multiprocessing.cpu_count())
    p.add_argument("--no-traffic", dest="traffic", action="store_false", help="no traffic manager")
    a = p.parse_args(argv)
    if min(a.seeds, a.robots, a.requests, a.jobs) < 1:
        p.error("--seeds, --robots, --requests and --jobs must be at least 1")
    if not a.gap > 0:
        p.error(f"--gap must be > 0 s, not {a.gap}")
    if a.only is not None:
        if min(a.only) < 0:
            p.error("--only: seeds are 0 or more")
        a.seeds = len(a.only)
    seeds = a.only if a.only is not None else range(a.seeds)
    work = [(seed, a.robots, a.requests, str(a.map), a.gap, a.traffic) for seed in seeds]
    t0 = time.perf_counter()
    results, cpu_s = [], 0.0
    with multiprocessing.Pool(min(a.jobs, a.seeds)) as pool:
        for seed, least, first, wall, cpu in pool.imap_unordered(_one, work):
            print(f"seed {seed:2d} ({wall:.0f} s wall, {cpu:.0f} s CPU): {least.line()}\n         {first.line()}",
                  flush=True)
            results.append((least, first))
            cpu_s += cpu
    wall = time.perf_counter() - t0
    card = Scorecard()
    runs = [r for pair in results for r in pair]
    card.info("fleet_bench_wall_s", f"{wall:.0f}", f"{a.seeds} seeds x 2 policies, --jobs {a.jobs}, "
                                                    f"mean gap {a.gap:g} s; traffic manager {'on' if a.traffic else 'OFF'}")
    card.info("fleet_bench_cpu_s", f"{cpu_s:.0f}", f"{cpu_s / len(results):.0f} s per seed (the wall time on an "
                                                  f"idle machine is about this over --jobs)")
    for policy, pick in (("least_cost", 0), ("first_idle", 1)):
        mine = [pair[pick] for pair in results]
        asked = sum(len(r.outcomes) for r in mine)
        once = sum(r.delivered_once for r in mine)
        stray = sum(r.stray_deliveries for r in mine)
        card.expect(f"fleet_delivered_exactly_once_{policy}", f"{once}/{asked}", once == asked and stray == 0, "all",
                    detail=f"{a.robots} robots, {a.requests} requests, {a.seeds} seeds, {a.map.stem}; "
                           f"{stray} deliveries of no request")
    collisions = sum(len(r.collisions) for r in runs)
    card.at_most("fleet_collisions", collisions, 0, fmt="{:d}", target_fmt="{:d}",
                 detail="robot-to-robot contacts, both policies")
    if a.traffic:
        unasked = sum(r.traffic.unasked for r in runs if r.traffic is not None)
        card.at_most("fleet_unasked_moves", unasked, 0, fmt="{:d}", target_fmt="{:d}",
                     detail="a robot reached a post it held no grant for, having asked for none (both policies)")
        card.info("fleet_to_and_fro", f"{sum(r.traffic.to_and_fro for r in runs if r.traffic is not None)}",
                  "robots let back onto the post they had left in a deadlock for robots not yet passed")
    detected = sum(r.traffic.deadlocks for r in runs if r.traffic is not None)
    broken = sum(r.deadlocks_broken for r in runs)
    card.info("fleet_deadlocks_detected", f"{detected}", "wait-for cycles the traffic manager saw, both policies")
    card.info("fleet_deadlocks_broken", f"{broken}", "by a reroute, a back-off or a robot giving up the tape behind it")
    left = sum(r.deadlocks_left for r in runs)
    card.at_most("fleet_deadlocks_unbroken", left, 0, fmt="{:d}", target_fmt="{:d}",
                 detail="wait-for cycles still standing at the end of a run")
    open_left = sum(1 for r in runs for o in r.outcomes if o.state not in ("delivered", "failed", "cancelled"))
    card.at_most("fleet_requests_left_open", open_left, 0, fmt="{:d}", target_fmt="{:d}",
                 detail="still open at the sim timeout (an unbroken deadlock leaves its requests open)")
    waits = [least.mean_wait for least, _ in results if least.mean_wait is not None]
    base = [first.mean_wait for _, first in results if first.mean_wait is not None]
    if not waits or not base:
        card.expect("fleet_wait_reduction_pct", "none", False, ">= 20", detail="no request was picked up")
        return card.exit_code()
    mean_wait, mean_base = statistics.fmean(waits), statistics.fmean(base)
    card.info("fleet_mean_wait_s", f"{mean_wait:.1f}", "request to pick-up, least cost (the dispatcher's choice)")
    card.info("fleet_mean_wait_first_idle_s", f"{mean_base:.1f}", "the same requests, first-idle baseline")
    card.at_least("fleet_wait_reduction_pct", 100.0 * (1.0 - mean_wait / mean_base), 20.0, fmt="{:.1f}",
                  target_fmt="{:.0f}", detail=f"{mean_wait:.1f} s vs {mean_base:.1f} s")
    return card.exit_code()


if __name__ == "__main__":
    sys.exit(main())
