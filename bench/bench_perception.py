#!/usr/bin/env python3
"""mailbot_perception speed: QR decode per frame, and sensor_node's CPU at 10 Hz with a camera feed."""
from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from mailbot_testing.ros_graph import RosMaster  # noqa: E402  (the project's one master helper)
from mailbot_sim.processes import stop_process, wait_for  # noqa: E402
from mailbot_perception.qr_camera import make_decoder  # noqa: E402
from mailbot_testing.qr_scene import draw_qr_frame  # noqa: E402

from _report import Scorecard  # noqa: E402


def bench_decode(width: int, height: int, rounds: int = 5, name: str = "zxing"):
    """(median ms, p95 ms) per frame over codes at several angles and bare floor, all decoded right."""
    decoder = make_decoder(name)
    frames = []
    for i, angle in enumerate((-40, -20, 0, 15, 35)):
        text = f"post{i + 1}"
        frames.append((text, draw_qr_frame(text, width, height, size=0.4 * height, rotation_deg=angle,
                                           tilt=0.3, seed=i)))
    frames.append((None, draw_qr_frame(None, width, height)))
    times = []
    for _ in range(rounds):
        for text, frame in frames:
            d = decoder.decode(frame)
            if d.text != text:
                raise SystemExit(f"bench: decoded {d.text!r}, expected {text!r}")
            times.append(d.ms)
    times.sort()
    return statistics.median(times), times[int(0.95 * (len(times) - 1))]


def _cpu_seconds(pgid: int) -> float:
    """utime + stime of every process in the group (rosrun execs; relays may fork)."""
    total = 0
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == pgid:
            total += int(fields[11]) + int(fields[12])
    return total / os.sysconf("SC_CLK_TCK")


def bench_sensor_node_cpu(configs, width: int = 320, height: int = 240, seconds: float = 6.0):
    """CPU % of one core used by sensor_node at 10 Hz, fed 10 Hz line readings and, when the config
    has the camera, camera frames (half of them showing a post, as when passing one); one per config."""
    with tempfile.TemporaryDirectory() as logs:
        master = RosMaster(Path(logs))
        os.environ["ROS_MASTER_URI"] = master.uri
        try:
            import rospy
            from sensor_msgs.msg import Image
            from std_msgs.msg import UInt8MultiArray
            rospy.init_node("bench_perception", anonymous=True, disable_signals=True)
            raw = rospy.Publisher("line_sensor/raw", UInt8MultiArray, queue_size=1)
            cam = rospy.Publisher("camera/image_raw", Image, queue_size=1)
            images = []
            for i in range(10):
                grey = draw_qr_frame("post3" if i < 5 else None, width, height, size=0.4 * height,
                                     rotation_deg=5 * i, seed=i)
                images.append(Image(height=height, width=width, encoding="mono8", step=width, data=grey.tobytes()))
            return [_measure(master, raw, cam, images, camera, seconds) for camera in configs]
        finally:
            master.stop()


def _measure(master, raw, cam, images, camera: bool, seconds: float) -> float:
    from std_msgs.msg import UInt8MultiArray
    node = subprocess.Popen(["rosrun", "mailbot_perception", "sensor_node",
                             "_camera:=" + ("topic" if camera else "none")], env=master.env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        if not wait_for(lambda: raw.get_num_connections() and (cam.get_num_connections() or not camera), 20,
                        period=0.05):
            raise SystemExit("bench: sensor_node did not subscribe")
        start, c0, n = None, 0.0, 0
        t_next = time.monotonic()
        end = time.monotonic() + 2.0 + seconds  # 2 s of warm-up are not counted
        while time.monotonic() < end:
            if start is None and time.monotonic() > end - seconds:
                start, c0 = time.monotonic(), _cpu_seconds(node.pid)
            raw.publish(UInt8MultiArray(data=bytes((1, 0, 1))))
            if camera:
                cam.publish(images[n % len(images)])
            n += 1
            t_next += 0.1
            time.sleep(max(0.0, t_next - time.monotonic()))
        return 100.0 * (_cpu_seconds(node.pid) - c0) / (time.monotonic() - start)
    finally:
        stop_process(node, grace=10.0)
        # the next node starts with no leftover connection
        wait_for(lambda: not (raw.get_num_connections() or cam.get_num_connections()), 10, period=0.05)


def main() -> int:
    card = Scorecard()
    for w, h, target in ((640, 480, 3), (320, 240, 1)):
        med, p95 = bench_decode(w, h)   # the sensor node's decoder (zxing-cpp)
        card.at_most(f"qr_decode_ms_per_frame_{w}x{h}", med, target, detail=f"zxing-cpp, median; p95 {p95:.2f}",
                     fmt="{:.2f}", target_fmt="{:g}")
        med, p95 = bench_decode(w, h, name="opencv")
        card.info(f"qr_decode_ms_per_frame_{w}x{h}_opencv", f"{med:.1f}", f"QRCodeDetector, median; p95 {p95:.1f}")
    with_camera, line_only = bench_sensor_node_cpu([True, False])
    card.at_most("sensor_node_cpu_percent_at_10hz_320x240", with_camera, 5, target_fmt="{:g}")
    card.at_most("sensor_node_cpu_percent_at_10hz_line_only", line_only, 5, target_fmt="{:g}")
    return card.exit_code()


if __name__ == "__main__":
    sys.exit(main())
