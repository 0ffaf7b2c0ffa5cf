#!/usr/bin/env python3
"""Fleet trials (issue 15) through the lockstep runner: 3 robots, 30 requests, the tunnels map, 20
seeds (mailbot_sim.fleet_lockstep: each robot's node cores and the dispatcher's core under one
simulated clock). Each seed's requests are served twice, by the dispatcher's least-cost choice and
by a first-idle-robot baseline (the robot idle longest that covers the trip), and the figures are:
every request delivered exactly once, zero robot-to-robot collisions, no request left unfinished
(a deadlock never broken leaves its requests open at the sim timeout), and the mean wait from
request to pick-up at least 20 % below the baseline's (both printed).

    python3 bench/bench_fleet.py [--seeds 20] [--robots 3] [--requests 30] [--jobs N]
    make bench BENCH=bench_fleet

Several minutes of CPU per seed: `--jobs` runs seeds in parallel (default: the cores). Without a
traffic manager the robots share the single-lane tapes unguarded, so collisions are counted, not
prevented: that figure misses until the traffic manager is wired in (`trial_pair(traffic_factory=)`).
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
    seed, robots, requests, map_path = args
    t0 = time.perf_counter()
    least, first = trial_pair(seed, robots, requests, Path(map_path))
    return seed, least, first, time.perf_counter() - t0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--robots", type=int, default=3)
    p.add_argument("--requests", type=int, default=30)
    p.add_argument("--map", type=Path, default=TUNNELS)
    p.add_argument("--jobs", type=int, default=multiprocessing.cpu_count())
    a = p.parse_args(argv)
    if min(a.seeds, a.robots, a.requests, a.jobs) < 1:
        p.error("--seeds, --robots, --requests and --jobs must be at least 1")
    work = [(seed, a.robots, a.requests, str(a.map)) for seed in range(a.seeds)]
    results = []
    with multiprocessing.Pool(min(a.jobs, a.seeds)) as pool:
        for seed, least, first, wall in pool.imap_unordered(_one, work):
            print(f"seed {seed:2d} ({wall:.0f} s): {least.line()}\n         {first.line()}", flush=True)
            results.append((least, first))
    card = Scorecard()
    asked = sum(len(least.outcomes) for least, _ in results)
    once = sum(least.delivered_once for least, _ in results)
    stray = sum(least.stray_deliveries for least, _ in results)
    card.expect("fleet_delivered_exactly_once", f"{once}/{asked}", once == asked and stray == 0, "all",
                detail=f"{a.robots} robots, {a.requests} requests, {a.seeds} seeds, {a.map.stem}; "
                       f"{stray} deliveries of no request")
    collisions = sum(len(least.collisions) for least, _ in results)
    card.at_most("fleet_collisions", collisions, 0, fmt="{:d}",
                 detail="robot-to-robot contacts, least-cost runs; no traffic manager in the loop yet")
    open_left = sum(1 for least, _ in results for o in least.outcomes if o.state not in ("delivered", "failed",
                                                                                        "cancelled"))
    card.at_most("fleet_requests_left_open", open_left, 0, fmt="{:d}",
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
