"""The sim node with `~robots`: several robots in one world on a real master, each its own Create 2
on its own pty (driven here over that pty), its sensors under its namespace, one /clock."""
import json
import signal
import time

import pytest
import serial

from create_driver import oi
from mailbot_perception.maps import maps_dir

TUNNELS = str(maps_dir() / "tunnels.yaml")


class Topic:
    def __init__(self, rospy, name, cls):
        self.msgs = []
        self.sub = rospy.Subscriber(name, cls, self.msgs.append, queue_size=100)

    def close(self):
        self.sub.unregister()


def _send(port: serial.Serial, *cmds: bytes) -> None:
    for c in cmds:
        port.write(c)
        port.flush()
        time.sleep(0.05)


def test_two_robots_in_one_world_each_on_its_pty_with_its_topics_and_their_collision(nodes, rospy_node, wait,
                                                                                     tmp_path):
    from sensor_msgs.msg import Image
    from std_msgs.msg import String, UInt8MultiArray
    line1 = Topic(rospy_node, "/mailbot1/line_sensor/raw", UInt8MultiArray)
    cam2 = Topic(rospy_node, "/mailbot2/camera/image_raw", Image)
    hits = Topic(rospy_node, "/sim/collisions", String)
    try:
        # mailbot1 on the mailroom facing t00, where mailbot2 stands 1.5 m ahead
        proc = nodes.rosrun("mailbot_sim", "mailbot_sim", "__name:=fleet_sim", map=TUNNELS, rate_factor=2.0,
                            floor_texture="false", link_dir=str(tmp_path / "ptys"),
                            robots="[{name: mailbot1, start: mailroom}, {name: mailbot2, start: t00, battery: 0.4}]")
        assert wait(lambda: rospy_node.has_param("/mailbot2/create_driver/dev") or proc.poll() is not None, 30)
        assert proc.poll() is None, proc.log_path.read_text()
        dev1 = rospy_node.get_param("/mailbot1/create_driver/dev")
        assert dev1 != rospy_node.get_param("/mailbot2/create_driver/dev")
        assert (tmp_path / "ptys" / "mailbot1" / "create2").exists()
        assert wait(lambda: line1.msgs and cam2.msgs, 30)
        assert hits.msgs == []
        with serial.Serial(dev1, 115200, timeout=0.5) as port:
            _send(port, oi.start(), oi.full(), oi.drive_direct(200, 200))
            assert wait(lambda: hits.msgs, 60), proc.log_path.read_text()[-2000:]
            _send(port, oi.drive_direct(0, 0))
        hit = json.loads(hits.msgs[0].data)
        assert (hit["a"], hit["b"], hit["count"]) == ("mailbot1", "mailbot2", 1) and hit["distance"] <= 0.34
        assert "mailbot1 and mailbot2 collided" in proc.log_path.read_text()
        proc.send_signal(signal.SIGINT)   # stops within seconds, its ptys closed
        assert wait(lambda: proc.poll() is not None, 10) and proc.returncode == 0
        assert not (tmp_path / "ptys" / "mailbot1" / "create2").exists()
    finally:
        for t in (line1, cam2, hits):
            t.close()


@pytest.mark.parametrize("robots, message", [
    ("[{name: mailbot1, start: nowhere}]", "~robots[0] (mailbot1): start 'nowhere' is not a post of map 'tunnels'"),
    ("[mailbot1, mailbot1]", "robot names given twice"),
])
def test_a_bad_robots_param_stops_the_sim_node_with_the_entry_and_why(nodes, wait, robots, message, tmp_path):
    proc = nodes.rosrun("mailbot_sim", "mailbot_sim", "__name:=fleet_sim_bad", map=TUNNELS, robots=robots,
                        link_dir=str(tmp_path))
    assert wait(lambda: proc.poll() is not None, 30)
    assert proc.returncode == 1 and message in proc.log_path.read_text()
