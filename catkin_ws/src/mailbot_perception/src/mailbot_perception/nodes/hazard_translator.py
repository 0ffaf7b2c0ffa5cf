"""ROS node: the Create's bumper, cliff and wheel drop topics -> obstacle/cliff/lifted perceptions.

:Subscribes:
    bumper (create_driver/Bumper), cliff (create_driver/Cliff), wheeldrop (std_msgs/Empty): as
    create_driver publishes them, once per sensor update.
:Publishes:
    perceptions (std_msgs/String): on each cliff update while anything is seen, e.g.
    ``obstacle(front) cliff(left)`` or ``lifted``, and one empty message when all has cleared
    (so that a latched perception of it ends at once). Nothing while all stays clear: the agent's
    other sensors are not crowded out.
"""
import rospy
from std_msgs.msg import Empty, String

from create_driver.msg import Bumper, Cliff
from mailbot_common.node_main import run_node
from mailbot_perception.hazards import Contacts, HazardPercepts


class HazardTranslator:
    def __init__(self) -> None:
        self.core = HazardPercepts()
        self._last = ""
        self.pub = rospy.Publisher("perceptions", String, queue_size=10)
        rospy.Subscriber("bumper", Bumper, self.on_bumper, queue_size=10)
        rospy.Subscriber("wheeldrop", Empty, lambda _: self.core.on_wheeldrop(), queue_size=10)
        rospy.Subscriber("cliff", Cliff, self.on_cliff, queue_size=10)

    def on_bumper(self, m: Bumper) -> None:
        self.core.on_bumper(Contacts(m.is_left_pressed, m.is_right_pressed, (
            m.is_light_left, m.is_light_front_left, m.is_light_center_left, m.is_light_center_right,
            m.is_light_front_right, m.is_light_right)))

    def on_cliff(self, m: Cliff) -> None:
        line = self.core.on_cliff((m.is_cliff_left, m.is_cliff_front_left, m.is_cliff_front_right,
                                   m.is_cliff_right))
        if line != self._last:
            rospy.loginfo("hazard_translator: %s", line or "all clear")
        if line or self._last:
            self.pub.publish(String(line))
        self._last = line


def main() -> None:
    run_node("hazard_translator", HazardTranslator)
