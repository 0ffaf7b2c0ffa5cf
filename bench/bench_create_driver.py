#!/usr/bin/env python3
"""create_driver speed: stream-decoder throughput, and the driver's CPU at the Create 2's 66 frames/s."""
import os
import random
import subprocess
import sys
import tempfile
import threading
import time
import xmlrpc.client

import serial

from create_driver import oi
from create_driver.driver import DEFAULT_STREAM_IDS, CreateDriver, DriverConfig
from mailbot_sim.processes import free_port, stop_process

from _report import Scorecard

TICKS = os.sysconf("SC_CLK_TCK")
DECODE_TARGET = 6600          # frames/s: 100x what the robot sends
CORE_FPS_TARGET = 60.0        # frames/s: the Create 2 streams 66; a few lost to startup jitter at most
CORE_CPU_TARGET = 5.0         # % of one core
NODE_CPU_TARGET = 15.0
MEASURE_S = 8.0


def bench_decode(card: Scorecard) -> None:
    rng = random.Random(0)
    frames = []
    for _ in range(20000):
        values = {pid: rng.randint(oi.PACKETS[pid].minimum, oi.PACKETS[pid].maximum)
                  for pid in DEFAULT_STREAM_IDS}
        frames.append(oi.encode_stream_frame(DEFAULT_STREAM_IDS, values))
    data = b"".join(frames)
    dec = oi.StreamDecoder(DEFAULT_STREAM_IDS)
    t0 = time.perf_counter()
    got = 0
    for i in range(0, len(data), 4096):
        got += len(dec.feed(data[i:i + 4096]))
    elapsed = time.perf_counter() - t0
    assert got == len(frames), (got, len(frames))
    card.at_least("decode_frames_per_s", got / elapsed, DECODE_TARGET, fmt="{:.0f}")


def start_virtual_create():
    proc = subprocess.Popen([sys.executable, "-c",
                             "from create_driver.nodes.virtual_create_node import main; main()"],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    line = proc.stdout.readline()
    if not line.startswith("port: "):
        proc.kill()
        raise RuntimeError(f"virtual_create said {line!r}")
    return proc, line.split(": ", 1)[1].strip()


def cpu_seconds(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICKS


def bench_core(card: Scorecard, port: str) -> None:
    driver = CreateDriver(lambda: serial.Serial(port, 115200, timeout=0.02), DriverConfig())
    stop = threading.Event()
    counted = []

    def loop():
        while not stop.is_set():
            counted.extend(driver.poll())
    t = threading.Thread(target=loop, daemon=True)
    t.start()
    time.sleep(1.0)
    n0, c0, w0 = len(counted), time.process_time(), time.monotonic()
    time.sleep(MEASURE_S)
    n1, c1, w1 = len(counted), time.process_time(), time.monotonic()
    stop.set()
    t.join(1)
    driver.close()
    fps = (n1 - n0) / (w1 - w0)
    card.at_least("driver_core_frames_per_s", fps, CORE_FPS_TARGET)
    card.at_most("driver_core_cpu_percent_at_66fps", 100 * (c1 - c0) / (w1 - w0), CORE_CPU_TARGET)


def bench_node(card: Scorecard, port: str) -> None:
    ros_port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://localhost:{ros_port}/", ROS_HOSTNAME="localhost")
    log = tempfile.TemporaryFile()
    core = subprocess.Popen(["roscore", "-p", str(ros_port)], env=env, stdout=log, stderr=log,
                            start_new_session=True)
    node = None
    try:
        proxy = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"])
        for _ in range(200):
            try:
                proxy.getPid("/bench")
                break
            except OSError:
                time.sleep(0.1)
        node = subprocess.Popen(["rosrun", "create_driver", "create_driver", f"_dev:={port}"], env=env,
                                stdout=log, stderr=log, start_new_session=True)
        time.sleep(4.0)
        if node.poll() is not None:
            raise RuntimeError("create_driver node exited")
        c0, w0 = cpu_seconds(node.pid), time.monotonic()
        time.sleep(MEASURE_S)
        c1, w1 = cpu_seconds(node.pid), time.monotonic()
        card.at_most("driver_node_cpu_percent_at_66fps", 100 * (c1 - c0) / (w1 - w0), NODE_CPU_TARGET)
    finally:
        for p in (node, core):
            if p is not None:
                stop_process(p, grace=10.0)


def main() -> int:
    card = Scorecard()
    bench_decode(card)
    vc, port = start_virtual_create()
    try:
        bench_core(card, port)
        bench_node(card, port)
    finally:
        vc.terminate()
        vc.wait(5)
    return card.exit_code()


if __name__ == "__main__":
    sys.exit(main())
