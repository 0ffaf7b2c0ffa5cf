#!/usr/bin/env python3
"""`make bags`: regenerate the golden bags (test/bags/*.bag) from short simulator missions.

Each bag is one mission on `launch/sim.launch` with fixed arguments (seed 0, no sensor noise, a plain
floor so the camera frames compress, the reasoner publishing its per-cycle percepts on
`reasoner/cycles`), recorded with `rosbag record --lz4` from before the nodes start until the
mission is complete. The bags hold the sensor-level topics (the replay tests' inputs) and what the
chain made of them (the replay tests' expected outputs); see test/bags/README.md.
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
import xmlrpc.client
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, List

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
from mailbot_sim.processes import (ignore_stop_signals, set_handlers, stop_process as _stop,  # noqa: E402
                                  terminate_as_interrupt, wait_for)
from mailbot_testing.ros_graph import RosMaster  # noqa: E402  (the tests' master helper)

BAG_DIR = REPO / "test" / "bags"
MAX_BAG_BYTES = 5 * 1024 * 1024

# Inputs of the chain (what a replay plays) and what the chain produced (what it is compared with).
SENSOR_TOPICS = ("/battery/charge_ratio", "/line_sensor/raw", "/camera/image_raw", "/inbox")
CHAIN_TOPICS = ("/perceptions", "/postPoint", "/setDestination", "/actions", "/outbox", "/cmd_vel",
                "/dock", "/undock", "/reasoner/cycles", "/reasoningPerformance", "/tf")
RECORDED_TOPICS = SENSOR_TOPICS + CHAIN_TOPICS


@dataclass(frozen=True)
class Mission:
    name: str
    start: str
    sender: str
    receiver: str
    dock: str = "post5"
    battery: float = 0.9
    wall_timeout: float = 120.0

    def launch_args(self) -> List[str]:
        return [f"start:={self.start}", f"battery:={self.battery}", "rate_factor:=1", "seed:=0",
                "line_flicker:=0.0", "qr_miss:=0.0", "floor_texture:=false", "publish_cycles:=true", f"perception:={PERCEPTION}"]


MISSIONS = (
    # One edge straight ahead: collect where the robot stands, deliver at the next post.
    Mission("post1_to_post2", start="post1", sender="post1", receiver="post2"),
    # Two edges with a turn at post2.
    Mission("post1_to_post3", start="post1", sender="post1", receiver="post3"),
)


# How the reasoner perceives in the bags; test_bag_replay_tier2 replays with the same.
PERCEPTION = "latched"


def wait_until(predicate: Callable[[], bool], timeout: float, what: str, period: float = 0.05) -> None:
    if not wait_for(predicate, timeout, period):
        raise RuntimeError(f"timed out after {timeout:g} s waiting for {what}")


def subscribers(uri: str, node: str) -> set:
    """Topics `node` subscribes to, from the master's system state."""
    _, _, (_, subs, _) = xmlrpc.client.ServerProxy(uri).getSystemState("/make_bags")
    return {topic for topic, nodes in subs if node in nodes}


def record_mission(m: Mission, out: Path, log_dir: Path) -> Path:
    previous_handlers = terminate_as_interrupt()
    master = RosMaster(log_dir)
    env = master.env
    procs = []
    try:
        # Set before the recorder starts, so that it stamps messages with simulated time.
        subprocess.run(["rosparam", "set", "/use_sim_time", "true"], env=env, check=True)
        bag = out / f"{m.name}.bag"
        recorder = subprocess.Popen(["rosbag", "record", "--lz4", "-O", str(bag), "__name:=golden_record",
                                     *RECORDED_TOPICS], env=env, stdout=open(log_dir / f"record-{m.name}.log", "wb"),
                                    stderr=subprocess.STDOUT, start_new_session=True)
        procs.append(recorder)
        wait_until(lambda: set(RECORDED_TOPICS) <= subscribers(master.uri, "/golden_record"), 20,
                   "rosbag record to subscribe")
        launch = subprocess.Popen(["roslaunch", str(REPO / "launch" / "sim.launch"), *m.launch_args()], env=env,
                                  stdout=open(log_dir / f"launch-{m.name}.log", "wb"), stderr=subprocess.STDOUT,
                                  start_new_session=True)
        procs.append(launch)
        os.environ.update(ROS_MASTER_URI=master.uri, ROS_HOSTNAME="localhost")
        import rospy
        from std_msgs.msg import String
        from mailbot_agent.progress import mission_messages
        if not rospy.core.is_initialized():
            rospy.init_node("make_bags", anonymous=True, disable_signals=True)
        outbox: List[str] = []
        sub = rospy.Subscriber("/outbox", String, lambda msg: outbox.append(msg.data), queue_size=1000)
        inbox = rospy.Publisher("/inbox", String, queue_size=10)
        # The mission goes out once the reasoner and the recorder both listen to inbox, and the sensors
        # have been running for a moment (the agent has perceived its post and its battery).
        wait_until(lambda: inbox.get_num_connections() >= 2 or launch.poll() is not None, 60,
                   "the reasoner to subscribe to inbox")
        if launch.poll() is not None:
            raise RuntimeError(f"roslaunch exited with {launch.returncode}; see {log_dir}")
        time.sleep(2.0)
        for text in mission_messages(m.sender, m.receiver, m.dock):
            inbox.publish(String(data=text))
        wait_until(lambda: any("missionComplete" in t for t in outbox) or launch.poll() is not None,
                   m.wall_timeout, f"mission {m.name} to complete")
        if launch.poll() is not None:
            raise RuntimeError(f"roslaunch exited with {launch.returncode} during {m.name}; see {log_dir}")
        time.sleep(1.0)  # the robot's stop and the last perceptions reach the bag
        sub.unregister()
        inbox.unregister()
        # SIGINT to the recorder's group (not its pid: Debian's wrapper script), then the .bag.active
        # becomes the .bag once the recorder has written its index.
        _stop(recorder, grace=10.0)
        wait_until(lambda: bag.exists() and not Path(str(bag) + ".active").exists(), 20, f"{bag.name} closed")
        return bag
    finally:
        ignore_stop_signals()
        for p in reversed(procs):
            _stop(p, grace=10.0)
        master.stop()
        set_handlers(previous_handlers)


def check_bag(bag: Path) -> str:
    """One line about the bag; raises when it is too big or misses a recorded topic."""
    from rosbags.rosbag1 import Reader
    size = bag.stat().st_size
    if size > MAX_BAG_BYTES:
        raise RuntimeError(f"{bag.name}: {size / 1e6:.1f} MB, over the {MAX_BAG_BYTES / 1e6:.0f} MB limit")
    with Reader(bag) as r:
        counts = {c.topic: c.msgcount for c in r.connections}
        duration = (r.end_time - r.start_time) / 1e9
    missing = [t for t in RECORDED_TOPICS if t not in ("/dock", "/undock") and not counts.get(t)]
    if missing:
        raise RuntimeError(f"{bag.name}: no messages on {', '.join(missing)}")
    return (f"{bag.name}: {size / 1e6:.2f} MB, {duration:.1f} s, "
            + ", ".join(f"{t.lstrip('/')} {n}" for t, n in sorted(counts.items())))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", help="missions to record (default: all): "
                    + ", ".join(m.name for m in MISSIONS))
    ap.add_argument("--out", type=Path, default=BAG_DIR)
    ap.add_argument("--in-process", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    chosen = [m for m in MISSIONS if not a.names or m.name in a.names]
    unknown = set(a.names) - {m.name for m in MISSIONS}
    if unknown:
        ap.error(f"unknown mission(s): {', '.join(sorted(unknown))}")
    a.out.mkdir(parents=True, exist_ok=True)
    if not a.in_process:
        # each mission in a process of its own: rospy's node is initialised once a process, on the
        # first mission's master, and the second mission's subscriptions went to that dead master (it hung)
        for m in chosen:
            rc = subprocess.call([sys.executable, str(Path(__file__).resolve()), "--in-process", "--out", str(a.out),
                                  m.name])
            if rc != 0:
                print(f"make_bags: {m.name} failed (exit {rc})", file=sys.stderr, flush=True)
                return rc
        return 0
    log_dir = Path(os.environ.get("ROS_HOME", REPO / ".ros_home")) / "make_bags"
    log_dir.mkdir(parents=True, exist_ok=True)
    for m in chosen:
        with tempfile.TemporaryDirectory(prefix="make_bags-") as tmp:
            print(f"make_bags: recording {m.name} ({m.sender} -> {m.receiver}, start {m.start}); "
                  f"logs in {log_dir}", flush=True)
            bag = record_mission(m, Path(tmp), log_dir)
            line = check_bag(bag)
            shutil.move(str(bag), a.out / bag.name)
            print(f"make_bags: {line}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
