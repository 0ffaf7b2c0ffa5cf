#!/usr/bin/env python3
"""mailbot_sim speed: sim step rate, camera render (+ Image serialisation) per frame, node CPU sped up.

The node is measured with a subscriber on each of its output topics (rospy serialises a message only
for the connections it has, so a node nobody listens to does a fraction of its real work), and the
figure counts only if every topic delivered what its rate promises over the window's sim time.
"""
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
from mailbot_sim.processes import free_port, stop_process, wait_for
from mailbot_sim.sim import SimConfig, Simulation
from mailbot_sim.world import World

from _report import Scorecard

# The node's outputs and their sim-time rates (its ~line_hz, ~camera_hz, ~tf_hz defaults).
OUTPUT_HZ = {"/line_sensor/raw": 20.0, "/camera/image_raw": 10.0, "/tf": 20.0}
# A connected subscriber must get this share of what the rates promise over the window: not all,
# because the window's edges cut a period and a tick can skip a camera frame when it overruns.
DELIVERED_SHARE = 0.9
RATE_FACTOR = 10.0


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


class Outputs:
    """The bench's subscribers to the node's topics: raw messages counted, sim time from /clock."""

    def __init__(self) -> None:
        import rospy
        from rosgraph_msgs.msg import Clock
        self.counts = dict.fromkeys(OUTPUT_HZ, 0)
        self.sim_time = None
        # AnyMsg: the bytes arrive as the node serialised them, and this process spends nothing on
        # deserialising images (the 2 cores are shared with the node under test).
        self.subs = [rospy.Subscriber(t, rospy.AnyMsg, self._count, callback_args=t, queue_size=1000)
                     for t in OUTPUT_HZ]
        self.subs.append(rospy.Subscriber("/clock", Clock, self._clock, queue_size=1000))

    def _count(self, _msg, topic: str) -> None:
        self.counts[topic] += 1

    def _clock(self, msg) -> None:
        self.sim_time = msg.clock.to_sec()

    def connected(self) -> bool:
        return self.sim_time is not None and all(s.get_num_connections() > 0 for s in self.subs)

    def snapshot(self):
        return dict(self.counts), self.sim_time


def bench_node_cpu(rate_factor: float = 10.0, seconds: float = 6.0):
    """(CPU % of one core used by the mailbot_sim node at rate_factor, sim seconds per wall second,
    {topic: (received, promised)}) with a subscriber on every output topic."""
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
            os.environ.update(ROS_MASTER_URI=env["ROS_MASTER_URI"], ROS_HOSTNAME="localhost")
            import rospy
            rospy.init_node("bench_sim", anonymous=True, disable_signals=True)
            outputs = Outputs()
            if not wait_for(outputs.connected, 30.0):
                raise SystemExit(f"bench_sim: the node's topics did not connect: {outputs.counts}")
            time.sleep(3.0)   # startup (imports, QR cache) is not steady state
            pid = _python_child(node.pid)
            (n0, s0), c0, t0 = outputs.snapshot(), _cpu_seconds(pid), time.monotonic()
            time.sleep(seconds)
            (n1, s1), c1, t1 = outputs.snapshot(), _cpu_seconds(pid), time.monotonic()
            delivered = {topic: (n1[topic] - n0[topic], hz * (s1 - s0)) for topic, hz in OUTPUT_HZ.items()}
            return 100.0 * (c1 - c0) / (t1 - t0), (s1 - s0) / (t1 - t0), delivered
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
    card = Scorecard()
    card.at_least("sim_steps_per_s", bench_steps(), 5000, fmt="{:.0f}", detail="10 ms physics + line sensor")
    code_ms, plain_ms = bench_camera()
    card.at_most("camera_render_publish_ms_per_frame_code_in_view", code_ms, 3, fmt="{:.2f}", target_fmt="{:g}")
    card.at_most("camera_render_publish_ms_per_frame_plain_floor", plain_ms, 1, fmt="{:.2f}", target_fmt="{:g}")
    cpu, ratio, delivered = bench_node_cpu(RATE_FACTOR)
    for topic, (got, promised) in delivered.items():
        card.at_least(f"sim_node_delivered{topic.replace('/', '_')}", got, DELIVERED_SHARE * promised,
                      fmt="{:.0f}", detail=f"{DELIVERED_SHARE:g} x {promised:.0f} promised by the sim time")
    # The CPU figure is worth only as much as the speed it was measured at: the node paces sim time
    # against the wall clock and lets it run slower when starved, so a slow node would look cheap.
    card.at_least("sim_node_sim_seconds_per_wall_second", ratio, 0.9 * RATE_FACTOR, fmt="{:.2f}",
                  detail=f"asked x{RATE_FACTOR:g}")
    card.at_most("sim_node_cpu_percent_at_rate_factor_10", cpu, 35, target_fmt="{:g}",
                 detail="a subscriber on each output")
    return card.exit_code()


if __name__ == "__main__":
    sys.exit(main())
