"""The mission runner asks `rosbag record` how much of /outbox it has: a bag stopped earlier lacks the end."""
import os
import subprocess

import pytest

from mailbot_common.polling import wait_for
from mailbot_sim.mission import _recorded_outbox
from mailbot_sim.processes import stop_process

pytestmark = pytest.mark.timeout(120)


def test_the_recorders_own_count_of_outbox_messages_is_read_and_matches_its_bag(ros_master, rospy_node, tmp_path):
    import rosbag
    from std_msgs.msg import String
    assert _recorded_outbox(ros_master.uri) == -1           # no recorder: nothing to wait for
    bag = tmp_path / "outbox.bag"
    recorder = subprocess.Popen(["rosbag", "record", "-O", str(bag), "/outbox"],
                                env=dict(os.environ, ROS_MASTER_URI=ros_master.uri),
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    pub = rospy_node.Publisher("/outbox", String, queue_size=100)
    try:
        assert wait_for(lambda: pub.get_num_connections() > 0 and _recorded_outbox(ros_master.uri) == 0, 30.0)
        for i in range(25):
            pub.publish(String(data=f"m{i}"))
        assert wait_for(lambda: _recorded_outbox(ros_master.uri) >= 25, 30.0), _recorded_outbox(ros_master.uri)
        assert _recorded_outbox(ros_master.uri) == 25
    finally:
        pub.unregister()
        stop_process(recorder, grace=8.0)
    with rosbag.Bag(str(bag)) as b:
        assert [m.data for _, m, _ in b.read_messages(topics=["/outbox"])] == [f"m{i}" for i in range(25)]
