"""The sim node stops on SIGINT and SIGTERM while it publishes to subscribers, at any point of its loop:
it exits 0, its last log line says why, and its virtual Create 2's port is gone (its clean-up ran)."""
import itertools
import os
import signal

import pytest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image
from std_msgs.msg import UInt8MultiArray

_ns = itertools.count()


# Several points of the loop: just after the first tick, and well into the run.
@pytest.mark.parametrize("sig,ticks", [(signal.SIGINT, 1), (signal.SIGINT, 400), (signal.SIGTERM, 150)])
def test_the_sim_node_stops_on_a_signal_with_its_subscribers_connected(nodes, rospy_node, wait, sig, ticks):
    ns = f"/simstop{next(_ns)}"
    clock = []
    subs = [rospy_node.Subscriber("/clock", Clock, clock.append, queue_size=1000),
            rospy_node.Subscriber(f"{ns}/line_sensor/raw", UInt8MultiArray, lambda m: None, queue_size=10),
            rospy_node.Subscriber(f"{ns}/camera/image_raw", Image, lambda m: None, queue_size=2)]
    try:
        proc = nodes.rosrun("mailbot_sim", "mailbot_sim", f"__ns:={ns}", rate_factor=5, max_tick_hz=1000)
        assert wait(lambda: len(clock) >= ticks or proc.poll() is not None, 60), proc.log_path.read_text()
        assert proc.poll() is None, proc.log_path.read_text()
        port = rospy_node.get_param(f"{ns}/create_driver/dev")
        assert os.path.lexists(port)
        os.killpg(proc.pid, sig)
        proc.wait(timeout=30)   # a failure bound only
        log = proc.log_path.read_text()
        assert proc.returncode == 0, log
        assert log.strip().splitlines()[-1].endswith(f"mailbot_sim: stopped by {sig.name}"), log[-2000:]
        assert "Traceback" not in log
        assert not os.path.lexists(port)
    finally:
        for s in subs:
            s.unregister()
