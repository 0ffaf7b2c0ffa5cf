#!/usr/bin/env python3
"""The Figure 6 mission on the simulator at rising speed-ups: the top sim/wall ratio that still delivers,
and the whole graph's CPU per simulated second there.

CPU is every process the run started (roslaunch, its master and all nodes), from the kernel's
accounting of waited-for children, so it is the graph's own cost, not this script's.
"""
import json
import resource
import subprocess
import sys
import time
from types import SimpleNamespace

from mailbot_sim.mission import MissionSpec, run

from _report import Scorecard

FACTORS = (2.0, 3.0, 4.0, 6.0, 8.0)


def children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def figure6(rate_factor: float):
    spec = MissionSpec(battery=0.28, drain_factor=60.0, charge_factor=200.0, rate_factor=rate_factor,
                       sim_timeout=1e9, wall_timeout=600.0)
    cpu0 = children_cpu()
    result = run(spec, emit=lambda line: None)
    return result, children_cpu() - cpu0


def one(factor: float) -> int:
    """One run in this process (rospy can be initialised once per process): prints a JSON line."""
    result, cpu = figure6(factor)
    print(json.dumps({"delivered": result.delivered, "reason": result.reason, "sim": result.sim_time,
                      "wall": result.wall_time, "cpu": cpu}))
    return 0


def main() -> int:
    if len(sys.argv) == 3 and sys.argv[1] == "--one":
        return one(float(sys.argv[2]))
    card = Scorecard()
    best = None
    for factor in FACTORS:
        t0 = time.monotonic()
        out = subprocess.run([sys.executable, __file__, "--one", str(factor)], capture_output=True, text=True)
        lines = [l for l in out.stdout.splitlines() if l.startswith("{")]
        if not lines:
            card.info(f"figure6_at_x{factor:g}", f"run failed: {out.stderr.strip().splitlines()[-1:]}")
            break
        d = json.loads(lines[-1])
        result = SimpleNamespace(delivered=d["delivered"], reason=d["reason"], sim_time=d["sim"], wall_time=d["wall"])
        cpu = d["cpu"]
        ratio = result.sim_time / result.wall_time if result.wall_time else 0.0
        card.info(f"figure6_at_x{factor:g}",
                  f"{'delivered' if result.delivered else 'NOT delivered (' + result.reason + ')'}, "
                  f"sim {result.sim_time:.1f} s in {time.monotonic() - t0:.1f} s wall (ratio {ratio:.2f}), "
                  f"graph cpu {cpu:.1f} s = {cpu / max(result.sim_time, 1e-9):.3f} cpu-s per sim s")
        if not result.delivered:
            break
        best = (factor, ratio, cpu / result.sim_time)
    if best is None:
        card.expect("figure6_top_speedup_sim_wall_ratio", "none delivered", False, ">= 2")
        return card.exit_code()
    factor, ratio, per_sim = best
    card.at_least("figure6_top_speedup_sim_wall_ratio", ratio, 2.0, fmt="{:.2f}", target_fmt="{:g}",
                  detail=f"at x{factor:g}, the top speed-up that delivered")
    card.at_most("figure6_graph_cpu_per_sim_second_at_top", per_sim, 1.0, fmt="{:.3f}", target_fmt="{:g}",
                 detail="cpu-s: the graph needs at most one core per sim/wall unit")
    return card.exit_code()


if __name__ == "__main__":
    sys.exit(main())
