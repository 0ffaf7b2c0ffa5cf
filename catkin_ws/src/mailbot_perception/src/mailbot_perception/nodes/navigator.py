"""ROS node: the A* navigator (paper section 5.4): post points + destination -> direction(DEST,DIR).

:ROS Parameters:
    ~map (str, maps/analogue.yaml): the map to plan on.
:Subscribes:
    postPoint (std_msgs/String): ``postPoint(CURRENT,PREVIOUS)`` from sensor_node.
    setDestination (std_msgs/String): a post name, e.g. ``post4``; one that is not a post is logged and
        the old destination stays.
:Publishes:
    perceptions (std_msgs/String): ``direction(DEST,DIR)`` for every post point,
        ``direction(unknown,unknown)`` before a destination is set.
"""
import threading

import rospy
from std_msgs.msg import String

from mailbot_common.node_main import run_node
from mailbot_perception.literals import LiteralError, parse_literal
from mailbot_perception.maps import MapError, default_map_path, load_map
from mailbot_perception.navigation import Navigator, UnknownPost


def parse_post_point(text: str):
    """(current, previous) from ``postPoint(C,P)``; LiteralError for anything else."""
    lit = parse_literal(text)
    if lit.functor != "postPoint" or len(lit.args) != 2:
        raise LiteralError(f"expected postPoint(CURRENT,PREVIOUS), got {text!r}")
    return lit.arg_atom(0), lit.arg_atom(1)


def parse_destination(text: str) -> str:
    """A bare post name (``post4``); a quoted one is accepted too."""
    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] == '"':
        text = text[1:-1]
    return text


class NavigatorNode:
    def __init__(self) -> None:
        self.nav = Navigator(load_map(rospy.get_param("~map", str(default_map_path()))))
        self.lock = threading.Lock()
        self.pub = rospy.Publisher("perceptions", String, queue_size=10)
        rospy.Subscriber("setDestination", String, self.on_destination, queue_size=10)
        rospy.Subscriber("postPoint", String, self.on_post_point, queue_size=10)
        rospy.loginfo(f"navigator: map '{self.nav.map.name}' with {len(self.nav.map.posts)} posts")

    def on_destination(self, msg: String) -> None:
        name = parse_destination(msg.data)
        with self.lock:
            try:
                self.nav.set_destination(name)
            except UnknownPost as exc:
                rospy.logwarn(f"setDestination: {exc}; keeping {self.nav.destination or 'no destination'}")
                return
        rospy.loginfo(f"destination: {name}")

    def on_post_point(self, msg: String) -> None:
        try:
            current, previous = parse_post_point(msg.data)
            with self.lock:
                answer = self.nav.direction(current, previous)
        except (LiteralError, UnknownPost) as exc:
            rospy.logwarn(f"postPoint: {exc}; no direction")
            return
        if answer.route:
            rospy.logdebug(f"route {' -> '.join(answer.route)}")
        self.pub.publish(String(answer.literal))


def main() -> None:
    run_node("navigator", NavigatorNode, refused=(MapError,))
