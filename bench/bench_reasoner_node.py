#!/usr/bin/env python3
"""Benchmark of the reasoner node (issue 4, Speed): perception -> action latency through a real master, vs a rospy relay.

Each trigger publishes `go(N)` on `perceptions`; the reasoner runs `+go(N) <- act(N).` and the time
until `act(N)` arrives on `actions` is the latency. The floor is measured in the same run: a trivial
rospy relay node (subscribe `perceptions`, publish a fixed action on `actions`). At 10 Hz both run
side by side (each in its own namespace, triggers interleaved), at 1 kHz one after the other.
`python3 bench_reasoner_node.py --relay` is that relay node. BENCH_TRIGGERS sets the trigger count.
"""
from __future__ import annotations

import os
import statistics
import sys
import tempfile
import threading
import time
import warnings
from pathlib import Path

from mailbot_sim.processes import wait_for as _wait_for

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import Scorecard  # noqa: E402

TRIGGERS = int(os.environ.get("BENCH_TRIGGERS", "1000"))
PROGRAM = "+go(N) <- act(N).\n"
# Half a core at 1 kHz: ~30 times the robot's perception rate (sensor node, battery, navigator at
# 10 Hz each), so a reasoner within it leaves the rest of a 2-core Raspberry Pi-class machine to the
# perception nodes; measured here: 18-28 % (relay 4-7 %) on the shared 2-core bench machine.
CPU_1KHZ_TARGET = 50.0
SPIN_S = 0.0003
# At 1 kHz the nodes run one at a time (they would compete for the 2 cores), in turns of BLOCK
# triggers, so that a burst of load on this shared machine falls on all of them alike rather than
# on whichever ran during it (a p99 of 1,000 samples is their 10th worst)
BLOCK = 100
WARM = 5   # triggers before each turn's, not measured: the first after an idle node is the slowest


def relay_main() -> None:
    import rospy
    from std_msgs.msg import String
    rospy.init_node("relay")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pub = rospy.Publisher("actions", String, queue_size=None)  # synchronous, as the reasoner's
    fixed = String("drive(forward)")
    rospy.Subscriber("perceptions", String, lambda _m: pub.publish(fixed), queue_size=None, tcp_nodelay=True)
    rospy.spin()


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


class Target:
    """One node under test: its namespace, its trigger publisher and the arrival times of its actions."""

    def __init__(self, rospy, ns: str, proc) -> None:
        from std_msgs.msg import String
        self.String, self.ns, self.proc = String, ns, proc
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.pub = rospy.Publisher(f"/{ns}/perceptions", String, queue_size=None)
        self.sent, self.got, self.by_n = [], [], {}
        self.cycles = 0
        self.unmeasured = set()   # trigger numbers not counted in the latencies
        self.sub = rospy.Subscriber(f"/{ns}/actions", String, self._on_action, queue_size=None, tcp_nodelay=True)
        self.perf = rospy.Subscriber(f"/{ns}/reasoningPerformance", String, self._on_cycle, queue_size=None)

    def _on_action(self, msg) -> None:
        now = time.perf_counter()
        # the reasoner answers go(N) with act(N); the relay with a fixed action, one per trigger
        if msg.data.startswith("act("):
            self.by_n[int(msg.data[4:-1])] = now
        self.got.append(now)

    def _on_cycle(self, _msg) -> None:
        self.cycles += 1

    def ready(self) -> bool:
        return self.pub.get_num_connections() > 0 and self.sub.get_num_connections() > 0

    def trigger(self, n: int) -> None:
        self.sent.append(time.perf_counter())
        self.pub.publish(self.String(f"go({n})"))

    def reset(self) -> None:
        self.sent, self.got, self.by_n, self.cycles, self.unmeasured = [], [], {}, 0, set()

    def latencies_ms(self):
        skip = self.unmeasured
        if self.by_n:  # each trigger against its own action; one never answered counts as missing
            return [(self.by_n[n] - s) * 1000.0 for n, s in enumerate(self.sent) if n in self.by_n and n not in skip]
        return [(g - s) * 1000.0 for n, (s, g) in enumerate(zip(self.sent, self.got)) if n not in skip]


def wait_for(pred, timeout: float) -> bool:
    return _wait_for(pred, timeout, period=0.01)


def drain(t: Target, n: int, timeout: float = 10.0) -> bool:
    """Empty perceptions, one cycle at a time, until the reasoner answered all n triggers of a run.

    With SAVI's semantics an event left behind by a cycle that took two triggers is handled only at
    a later perception; not drained, it is answered during the next run, one trigger late, and
    counted against that run's trigger of the same N (a 10 Hz p50 of 100 ms after a 100 Hz warm-up).
    """
    deadline = time.monotonic() + timeout
    while len(t.by_n) < n and time.monotonic() < deadline:
        cycles = t.cycles
        t.pub.publish(t.String(""))
        wait_for(lambda: t.cycles > cycles, 1.0)
    return len(t.by_n) >= n


def run_rate(targets, hz: float, n: int, settle: bool = True, first: int = 0) -> None:
    """n triggers per target at `hz` (go(first) on), the targets' triggers spread evenly over each period."""
    period = 1.0 / hz
    start = time.perf_counter() + 0.05
    for i in range(n):
        for k, t in enumerate(targets):
            due = start + i * period + k * period / len(targets)
            while True:
                left = due - time.perf_counter()
                if left <= 0:
                    break
                # sleep to just before the trigger, then spin: a thread spinning longer keeps taking
                # the GIL from this process's own subscribers, whose arrival times are the figures
                time.sleep(left - SPIN_S if left > SPIN_S else 0)
            t.trigger(first + i)
    if settle:
        for t in targets:
            wait_for(lambda: len(t.got) >= n, 2)


def report(card: Scorecard, label: str, reasoner: Target, relay: Target) -> None:
    r, f = reasoner.latencies_ms(), relay.latencies_ms()
    rp50, rp99, fp50, fp99 = pct(r, .5), pct(r, .99), pct(f, .5), pct(f, .99)
    card.at_least(f"{label}_triggers", min(len(r), len(f)), 1000, fmt="{:d}",
                  detail=f"measured {len(r)} reasoner / {len(f)} relay; sent {len(reasoner.sent)} / "
                         f"{len(relay.sent)}, actions received {len(reasoner.got)} / {len(relay.got)}")
    card.info(f"{label}_relay_p50_ms", f"{fp50:.3f}", "the floor")
    card.info(f"{label}_relay_p99_ms", f"{fp99:.3f}", "the floor")
    card.at_most(f"{label}_reasoner_p50_ms", rp50, fp50 + 0.5, fmt="{:.3f}",
                 detail=f"relay + 0.5; difference {rp50 - fp50:+.3f}")
    card.at_most(f"{label}_reasoner_p99_ms", rp99, 2 * fp99, fmt="{:.3f}", detail=f"2 x relay; ratio {rp99 / fp99:.2f}")


def backlog(label: str, t: Target) -> tuple:
    """Whether the node kept up with a run at 1 kHz (every trigger answered, latency not growing):
    the arguments of its Scorecard.expect line, printed after the latencies."""
    lat = t.latencies_ms()
    tenth = max(1, len(lat) // 10)
    first, last = statistics.median(lat[:tenth]), statistics.median(lat[-tenth:])
    answered = len(t.by_n)
    keeps_up = answered == len(t.sent) and last <= max(2 * first, first + 0.5)
    return (f"{label}_keeps_up", "yes" if keeps_up else "NO", keeps_up, "yes",
            f"answered {answered}/{len(t.sent)}, p50 first tenth {first:.3f} ms, "
            f"last tenth {last:.3f} ms, {t.cycles} cycles")


def main() -> int:
    from mailbot_testing.ros_graph import NodeLauncher, RosMaster

    card = Scorecard()
    logs = Path(tempfile.mkdtemp(prefix="bench_reasoner_node_"))
    master = RosMaster(logs)
    os.environ["ROS_MASTER_URI"] = master.uri
    nodes = NodeLauncher(master, logs)
    try:
        import rospy
        rospy.init_node("bench_reasoner_node", anonymous=True, disable_signals=True)
        asl = logs / "trigger.asl"
        asl.write_text(PROGRAM)
        reasoner_proc = nodes.run("rosrun", "mailbot_agent", "reasoner", f"_asl:={asl}", "__ns:=bench_reasoner",
                                  name="reasoner")
        busy_proc = nodes.run("rosrun", "mailbot_agent", "reasoner", f"_asl:={asl}", "_cycle_while_busy:=true",
                              "__ns:=bench_busy", name="reasoner_busy")
        relay_proc = nodes.run(sys.executable, str(Path(__file__).resolve()), "--relay", "__ns:=bench_relay",
                               name="relay")
        reasoner = Target(rospy, "bench_reasoner", reasoner_proc)
        busy = Target(rospy, "bench_busy", busy_proc)
        relay = Target(rospy, "bench_relay", relay_proc)
        if not wait_for(lambda: reasoner.ready() and relay.ready() and busy.ready(), 30):
            print(f"bench_reasoner_node: nodes did not connect; logs in {logs}", file=sys.stderr)
            return 1
        # warm-up (connections, imports, parser caches), not measured
        run_rate([reasoner, relay, busy], 100.0, 50)
        drain(reasoner, 50)
        drain(busy, 50)
        for t in (reasoner, relay):
            t.reset()

        run_rate([reasoner, relay], 10.0, TRIGGERS)
        report(card, "10hz", reasoner, relay)
        drain(reasoner, TRIGGERS)

        # keeping up: each reasoner alone, TRIGGERS in one go (a backlog grows over a run)
        kept = {}
        for label, t in (("1khz_reasoner", reasoner), ("1khz_cycle_while_busy", busy)):
            t.reset()
            run_rate([t], 1000.0, TRIGGERS, settle=False)
            wait_for(lambda: len(t.got) >= TRIGGERS, 2)
            kept[label] = backlog(label, t)
            drain(t, TRIGGERS)
        # latency and CPU: one node at a time, in turns of BLOCK triggers
        for t in (relay, reasoner, busy):
            t.reset()
            t.cpu_s = t.wall_s = 0.0
        for turn in range(0, TRIGGERS, BLOCK):
            n = WARM + min(BLOCK, TRIGGERS - turn)
            for t in (relay, reasoner, busy):
                first = len(t.sent)
                t.unmeasured.update(range(first, first + WARM))
                cpu0, wall0 = cpu_seconds(t.proc.pid), time.monotonic()
                run_rate([t], 1000.0, n, settle=False, first=first)
                t.cpu_s += cpu_seconds(t.proc.pid) - cpu0
                t.wall_s += time.monotonic() - wall0
                wait_for(lambda: len(t.got) >= first + n, 2)
                if t is not relay:
                    drain(t, first + n)
        for t in (relay, reasoner, busy):
            t.cpu = t.cpu_s / t.wall_s * 100.0
        report(card, "1khz", reasoner, relay)
        keeps_up = card.expect(*kept["1khz_reasoner"])
        report(card, "1khz_cycle_while_busy", busy, relay)
        card.expect(*kept["1khz_cycle_while_busy"])
        card.at_most("1khz_reasoner_cpu_percent_of_one_core", reasoner.cpu, CPU_1KHZ_TARGET, fmt="{:.0f}",
                     target_fmt="{:g}", detail=f"relay {relay.cpu:.0f}")
        card.at_most("1khz_cycle_while_busy_cpu_percent_of_one_core", busy.cpu, CPU_1KHZ_TARGET, fmt="{:.0f}",
                     target_fmt="{:g}", detail=f"relay {relay.cpu:.0f}")
        card.info("paper_jason_cycle_ms", "100-106", "the paper's robot, for comparison")
        if not keeps_up:
            print("note: Jason handles one event per cycle, so two triggers taken by one cycle need a second "
                  "cycle; the reasoner runs it at once while external events are queued (~keep_up, the "
                  "default): a backlog here means that cycle did not run")
        return card.exit_code()
    finally:
        nodes.stop_all()
        master.stop()


if __name__ == "__main__":
    if "--relay" in sys.argv:
        relay_main()
    else:
        sys.exit(main())
