"""ROS node: battery/charge_ratio -> battery(...) perceptions (paper section 5.1).

:ROS Parameters:
    ~low (float, 0.25): below it, battery(low).
    ~full (float, 0.99): above it, battery(ok) battery(full).
    ~gap_warn (float, 2.0): wall s between two readings handled after which a gap is logged (the
        node was stopped or starved, and the agent had no battery perception meanwhile).
:Subscribes:
    battery/charge_ratio (std_msgs/Float32): charge as a ratio of capacity, from create_driver.
:Publishes:
    perceptions (std_msgs/String): one message per charge reading, e.g. ``battery(ok) battery(full)``.
"""
import time

import rospy
from std_msgs.msg import Float32, String

from mailbot_common.node_main import run_node
from mailbot_perception.battery import BadCharge, BatteryThresholds, battery_message
from mailbot_perception.stream_gap import GapWatch


class BatteryTranslator:
    def __init__(self) -> None:
        self.thresholds = BatteryThresholds(low=float(rospy.get_param("~low", 0.25)),
                                            full=float(rospy.get_param("~full", 0.99)))
        self.gap = GapWatch("battery/charge_ratio", float(rospy.get_param("~gap_warn", 2.0)))
        self.pub = rospy.Publisher("perceptions", String, queue_size=10)
        # queue_size=1: after a pause only the newest reading is news, not the backlog (a burst of stale perceptions)
        self.sub = rospy.Subscriber("battery/charge_ratio", Float32, self.on_charge, queue_size=1)

    def on_charge(self, msg: Float32) -> None:
        gap = self.gap.arrived(time.monotonic())
        if gap is not None:
            rospy.logwarn(f"battery_translator: {gap}")
        try:
            text = battery_message(msg.data, self.thresholds)
        except BadCharge as exc:
            rospy.logwarn_throttle(10.0, f"battery/charge_ratio: {exc}; no perception made")
            return
        self.pub.publish(String(text))


def main() -> None:
    run_node("battery_translator", BatteryTranslator)
