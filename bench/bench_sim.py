#!/usr/bin/env python3
"""mailbot_sim speed: sim step rate, camera render (+ Image serialisation) per frame, node CPU sped up."""
from __future__ import annotations

import io
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Optional

import serial

from create_driver import oi
from create_driver.virtual_create import VirtualCreate
from mailbot_perception.maps import default_map_path, load_map
from mailbot_sim.kinematics import Pose
from mailbot_sim.processes import free_port, stop_process
from mailbot_sim.sim import SimConfig, Simulation
from mailbot_sim.world import World



def _driving_sim(config: SimConfig, map_path: Optional[Path] = None):
    m = load_map(map_path or default_map_path())
    vc = VirtualCreate(charge_ratio=0.9, auto_dock_s=None)
    port = serial.Serial(vc.port, 115200, timeout=0.1)
    port.write(oi.start() + oi.full() + oi.drive_direct(30, 50))   # a slow arc over tape and posts
    port.flush()
    deadline = time.monotonic() + 2.0
    while vc.wheel_speeds == (0.0, 0.0) and time.monotonic() < deadline:
        vc.service()
    first = next(iter(m.posts))
    return Simulation(m, vc, World(m).start_pose(first), config), vc, port


def bench_steps(seconds: float = 1.5) -> float:
    """Steps of 10 ms sim per wall second, physics + line sensor every step, no camera."""
    sim, vc, port = _driving_sim(SimConfig(line_period=0.01, camera_period=1e9))
    sim.step(0.01)
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for _ in range(100):
            sim.step(0.01)
        n += 100
    rate = n / (time.perf_counter() - t0)
    port.close()
    vc.close()
    return rate


def bench_camera(frames: int = 300) -> tuple:
    """(ms per frame with a code in view, ms per plain frame), render + sensor_msgs/Image serialisation."""
    from sensor_msgs.msg import Image
    sim, vc, port = _driving_sim(SimConfig())
    msg = Image(height=240, width=320, encoding="mono8", step=320)
    results = []
    post = sim.world.map.post(next(iter(sim.world.map.posts)))
    for pose in (World(sim.world.map).start_pose(post.name), None):
        if pose is None:   # halfway along the first edge: no post in view
            e = sim.world.map.edges[0]
            (x0, y0), (x1, y1) = e.tape[0], e.tape[-1]
            pose = Pose((x0 + x1) / 2, (y0 + y1) / 2, 0.0)
        sim.pose = pose
        buf = io.BytesIO()
        t0 = time.perf_counter()
        for _ in range(frames):
            frame, _ = sim.camera_frame()
            msg.data = frame.tobytes()
            buf.seek(0)
            msg.serialize(buf)
        results.append((time.perf_counter() - t0) / frames * 1000.0)
    port.close()
    vc.close()
    return tuple(results)



def _cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def bench_node_cpu(rate_factor: float = 10.0, seconds: float = 6.0) -> float:
    """CPU % of one core used by the mailbot_sim node at rate_factor, with nobody subscribed."""
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://localhost:{port}/", ROS_HOSTNAME="localhost")
    with tempfile.TemporaryDirectory() as logs:
        env["ROS_LOG_DIR"] = logs
        core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, start_new_session=True)
        node = None
        try:
            time.sleep(2.0)
            node = subprocess.Popen(["rosrun", "mailbot_sim", "mailbot_sim", f"_rate_factor:={rate_factor}",
                                     "_start:=post1"], env=env, stdout=subprocess.DEVNULL,
                                    stderr=subprocess.DEVNULL, start_new_session=True)
            time.sleep(3.0)   # startup (imports, QR cache) is not steady state
            pid = _python_child(node.pid)
            c0, t0 = _cpu_seconds(pid), time.monotonic()
            time.sleep(seconds)
            return 100.0 * (_cpu_seconds(pid) - c0) / (time.monotonic() - t0)
        finally:
            for p in (node, core):
                if p is not None:
                    stop_process(p, grace=10.0)


def _python_child(pid: int) -> int:
    """rosrun execs a relay script; follow children until the process running the node."""
    for _ in range(50):
        children = Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
        if not children:
            return pid
        pid = int(children[0])
    return pid


def main() -> int:
    steps = bench_steps()
    print(f"sim_steps_per_s (10 ms physics + line sensor): {steps:.0f} (target >= 5000)")
    code_ms, plain_ms = bench_camera()
    print(f"camera_render_publish_ms_per_frame (code in view): {code_ms:.2f} (target <= 3)")
    print(f"camera_render_publish_ms_per_frame (plain floor): {plain_ms:.2f} (target <= 1)")
    cpu = bench_node_cpu()
    print(f"sim_node_cpu_percent_at_rate_factor_10: {cpu:.1f} (target <= 35)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
