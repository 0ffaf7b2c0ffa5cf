"""ROS node: battery/charge_ratio -> battery(...) perceptions (paper section 5.1).

:ROS Parameters:
    ~low (float, 0.25): below it, battery(low).
    ~full (float, 0.99): above it, battery(ok) battery(full).
    ~gap_warn (float, 2.0): wall s between two readings handled after which a gap is logged (the
        node was stopped or starved, and the agent had no battery perception meanwhile).
:Subscribes:
    battery/charge_ratio (std_msgs/Float32): charge as a ratio of capacity, from create_driver.
:Publishes:
    perceptions (std_msgs/String): one message per believable charge reading, e.g. ``battery(ok) battery(full)``.

A reading that cannot be true (not a number, outside [0, 1], a jump no battery makes:
`mailbot_perception.battery.ChargeFilter`) makes no perception and is logged with the reason.
"""
import time

import rospy
from std_msgs.msg import Float32, String

from mailbot_common.node_main import run_node
from mailbot_perception.battery import BadCharge, BatteryThresholds, ChargeFilter
from mailbot_perception.stream_gap import GapWatch


class BatteryTranslator:
    def __init__(self) -> None:
        self.thresholds = BatteryThresholds(low=float(rospy.get_param("~low", 0.25)),
                                            full=float(rospy.get_param("~full", 0.99)))
        self.gap = GapWatch("battery/charge_ratio", float(rospy.get_param("~gap_warn", 2.0)))
        self.filter = ChargeFilter()
        self.logged = {}   # kind of refusal -> when last logged (monotonic): each kind at most every 10 s
        self.pub = rospy.Publisher("perceptions", String, queue_size=10)
        # queue_size=10: a burst is read in order (the charge filter judges each reading against the
        # one before), and after a pause the backlog handled is one second of readings at most
        self.sub = rospy.Subscriber("battery/charge_ratio", Float32, self.on_charge, queue_size=10)

    def on_charge(self, msg: Float32) -> None:
        gap = self.gap.arrived(time.monotonic())
        if gap is not None:
            rospy.logwarn(f"battery_translator: {gap}")
        try:
            text = self.filter.message(msg.data, rospy.get_time(), self.thresholds)
        except BadCharge as exc:
            now = time.monotonic()
            if now - self.logged.get(self.filter.last_kind, -1e9) >= 10.0:
                self.logged[self.filter.last_kind] = now
                rospy.logwarn(f"battery/charge_ratio: {exc}; no perception made ({self.filter.dropped} dropped so far)")
            return
        self.pub.publish(String(text))


def main() -> None:
    run_node("battery_translator", BatteryTranslator)
