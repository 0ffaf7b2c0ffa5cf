#!/usr/bin/env python3
"""Benchmark of the AgentSpeak reasoner (issue 3, Speed): cycle time, fresh-process run, memory, scaling."""
from __future__ import annotations

import gc
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from conftest import CONFORMANCE  # noqa: E402
from jasonpy import Agent, ScriptedArchitecture  # noqa: E402

from _report import Scorecard  # noqa: E402

SCENARIO = "a_full_mission_L"
RECURSION_CYCLES = int(os.environ.get("BENCH_RECURSION_CYCLES", "1000000"))


def scenario_files():
    conf = CONFORMANCE
    return (conf / "listings.asl", conf / "scenarios" / f"{SCENARIO}.percepts",
            conf / "scenarios" / f"{SCENARIO}.inbox")


def cycle_times(program_text: str, lines, inbox_text: str, runs: int, extra=None, cold: bool = True):
    """Per-cycle times (µs) over `runs` replays; percept strings are parsed inside each cycle.

    cold: the agent's percept cache (strings -> literals, jasonpy's Agent.parse_percepts) is emptied
    before every cycle, outside the timed window, so every percept of every sample is really parsed;
    warm: the cache fills within a run, as in a node whose sensors repeat the same strings.
    """
    times = []
    for _ in range(runs):
        arch = ScriptedArchitecture(lines, ScriptedArchitecture.read_inbox(inbox_text))
        ag = Agent.from_text(program_text, arch=arch)
        if extra is not None:
            extra(ag)
        ag._percept_cache.clear()
        gc.disable()
        for _ in range(len(lines)):
            if cold:
                ag._percept_cache.clear()
            t0 = time.perf_counter_ns()
            ag.reasoning_cycle()
            times.append((time.perf_counter_ns() - t0) / 1000.0)
        gc.enable()
    return times


def p99(xs):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(0.99 * (len(xs) - 1))))]


def fresh_process_ms(asl: Path, percepts: Path, inbox: Path, runs: int = 5) -> float:
    # the interpreter alone, as `pip install catkin_ws/src/jasonpy` has it: no devel space, no ROS
    env = dict(os.environ, PYTHONPATH=str(REPO / "catkin_ws" / "src" / "jasonpy" / "src"))
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, "-m", "jasonpy.asl_debug", str(asl), str(percepts),
                            "--inbox", str(inbox)], capture_output=True, env=env)
        out.append((time.perf_counter() - t0) * 1000.0)
        if r.returncode != 0:
            raise RuntimeError(r.stderr.decode())
    return statistics.median(out)


def rss_kb() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * (os.sysconf("SC_PAGE_SIZE") // 1024)


def memory_growth(cycles: int):
    ag = Agent.from_text("!followPath.\n+!followPath <- !followPath.\n")
    for _ in range(cycles // 10):
        ag.reasoning_cycle()
    gc.collect()
    base = rss_kb()
    for _ in range(cycles - cycles // 10):
        ag.reasoning_cycle()
    gc.collect()
    end = rss_kb()
    depth = max((len(i) for i in ag.intentions()), default=0)
    return base, end, depth


def add_load(ag: Agent) -> None:
    from jasonpy.syntax.parser import parse_plan
    from jasonpy.syntax.terms import Num, SOURCE_SELF, Struct
    for k in range(10000):
        ag.pl.add(parse_plan(f"+!other{k}(X) : other{k}(X) <- act{k}(X)."))
    for k in range(100000):
        ag.bb.add(Struct(f"fact{k % 1000}", (Num(k),), (SOURCE_SELF,)))


def main() -> int:
    card = Scorecard()
    asl, percepts, inbox = scenario_files()
    text = asl.read_text()
    lines = percepts.read_text().split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    inbox_text = inbox.read_text()
    cycle_times(text, lines, inbox_text, 5)  # warm-up
    t = cycle_times(text, lines, inbox_text, 100)
    med, tail = statistics.median(t), p99(t)
    card.at_most("cycle_median_us", med, 20, target_fmt="{:g}",
                 detail=f"{SCENARIO}, {len(lines)} cycles, percepts parsed, cache cold")
    card.at_most("cycle_p99_us", tail, 150, target_fmt="{:g}", detail="cache cold")
    warm = statistics.median(cycle_times(text, lines, inbox_text, 100, cold=False))
    # The same 20 µs: before the cold figure existed this one was reported as "percepts parsed".
    card.at_most("cycle_median_us_cache_warm", warm, 20, target_fmt="{:g}",
                 detail="percept strings seen before, as a node's sensors repeat them")
    card.at_most("fresh_process_run_ms", fresh_process_ms(asl, percepts, inbox), 150, fmt="{:.0f}",
                 detail="load included")
    t0 = time.perf_counter()
    base, end, depth = memory_growth(RECURSION_CYCLES)
    el = time.perf_counter() - t0
    card.within("memory_growth_pct", 100.0 * (end - base) / base, -5, 5, fmt="{:+.1f}",
                detail=f"over {RECURSION_CYCLES} cycles of +!followPath <- !followPath: rss {base} -> {end} kB, "
                       f"stack depth {depth}, {el:.1f} s")
    t_big = cycle_times(text, lines, inbox_text, 30, extra=add_load)
    med_big = statistics.median(t_big)
    card.at_most("cycle_median_ratio_with_10000_plans_100000_beliefs", med_big / med, 1.5, fmt="{:.2f}",
                 detail=f"cycle median {med_big:.1f} us, cache cold")
    return card.exit_code()


if __name__ == "__main__":
    sys.exit(main())
