#!/usr/bin/env python3
"""jasonpy beside Jason 3.3.2 (issue 12, Speed): the debug tools' per-cycle mean and fresh-run time.

Both tools run b_low_battery_mission_L as fresh processes: once as it is (156 cycles) and once
repeated 39 times (6,084 cycles). The per-cycle mean is (long - short) / (6,084 - 156) cycles, so
that start-up (Python's imports, the JVM) cancels out; the fresh-run time is the short run's.
Jason is the oracle of tools/jason-oracle (ORACLE, default ~/.cache/jason-oracle); without it
only jasonpy's own targets are checked, and the ratios are reported as not measured.
"""
from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from conftest import CONFORMANCE  # noqa: E402

from _report import Scorecard  # noqa: E402

SCENARIO = "b_low_battery_mission_L"
REPEAT = 39
RUNS = int(os.environ.get("BENCH_SIDE_RUNS", "5"))


def fastest_ms(cmd, runs: int = RUNS, env=None) -> float:
    """Wall-clock time of a fresh process, the fastest of `runs` (on a shared machine the others
    carry other processes' time, for both tools alike); its median CPU time goes to CPU_MS."""
    out, cpu = [], []
    for _ in range(runs):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, env=env)
        out.append((time.perf_counter() - t0) * 1000.0)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append((r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime) * 1000.0)
        if r.returncode != 0:
            raise RuntimeError(f"{cmd[0]} failed: {r.stderr.decode()[-500:]}")
    CPU_MS[tuple(cmd)] = statistics.median(cpu)
    return min(out)


CPU_MS = {}


def main() -> int:
    card = Scorecard()
    asl = CONFORMANCE / "listings.asl"
    percepts = CONFORMANCE / "scenarios" / f"{SCENARIO}.percepts"
    inbox = CONFORMANCE / "scenarios" / f"{SCENARIO}.inbox"
    short_n = len(percepts.read_text().splitlines())
    with tempfile.TemporaryDirectory() as tmp:
        long_percepts = Path(tmp) / f"{SCENARIO}_x{REPEAT}.percepts"
        long_percepts.write_text(percepts.read_text() * REPEAT)
        long_n = short_n * REPEAT
        env = dict(os.environ, PYTHONPATH=str(REPO / "catkin_ws" / "src" / "jasonpy" / "src"))

        def py(p):
            return [sys.executable, "-m", "jasonpy.asl_debug", str(asl), str(p), "--inbox", str(inbox)]

        py_short = fastest_ms(py(percepts), env=env)
        py_long = fastest_ms(py(long_percepts), env=env)
        py_cycle_us = (py_long - py_short) * 1000.0 / (long_n - short_n)
        card.at_most("jasonpy_fresh_run_ms", py_short, 150, fmt="{:.0f}",
                     detail=f"asl_debug, {SCENARIO}, {short_n} cycles, load included")
        card.info("jasonpy_cycle_mean_us", f"{py_cycle_us:.1f}",
                  f"({long_n}-cycle run - {short_n}-cycle run) / {long_n - short_n}")
        card.info("jasonpy_cpu_ms", f"{CPU_MS[tuple(py(percepts))]:.0f} / {CPU_MS[tuple(py(long_percepts))]:.0f}",
                  f"user+sys of the {short_n}- and {long_n}-cycle runs")

        oracle = Path(os.environ.get("ORACLE", Path.home() / ".cache" / "jason-oracle")) / "jason_debug"
        if not os.access(oracle, os.X_OK):
            card.info("jason_ratios", "not measured", f"no Jason oracle at {oracle} (tools/jason-oracle/build.sh)")
            return card.exit_code()

        def java(p):
            return [str(oracle), str(asl), str(p), "--inbox", str(inbox), "--agent-name", "0"]

        j_short = fastest_ms(java(percepts))
        j_long = fastest_ms(java(long_percepts))
        j_cycle_us = (j_long - j_short) * 1000.0 / (long_n - short_n)
        card.info("jason_fresh_run_ms", f"{j_short:.0f}", "the same scenario under Jason 3.3.2")
        card.info("jason_cycle_mean_us", f"{j_cycle_us:.1f}", "the same difference of runs")
        card.info("jason_cpu_ms", f"{CPU_MS[tuple(java(percepts))]:.0f} / {CPU_MS[tuple(java(long_percepts))]:.0f}",
                  "user+sys, all of the JVM's threads")
        card.at_most("cycle_mean_ratio_jasonpy_to_jason", py_cycle_us / j_cycle_us, 0.25, fmt="{:.2f}",
                     detail=f"{py_cycle_us:.1f} us against {j_cycle_us:.1f} us")
        card.at_most("fresh_run_ratio_jasonpy_to_jason", py_short / j_short, 0.5, fmt="{:.2f}",
                     detail=f"{py_short:.0f} ms against {j_short:.0f} ms")
    return card.exit_code()


if __name__ == "__main__":
    sys.exit(main())
