"""ROS node: the A* navigator (paper section 5.4): post points + destination -> direction(DEST,DIR).

:ROS Parameters:
    ~map (str, maps/analogue.yaml): the map to plan on.
    ~traffic (str, ""): the traffic manager (e.g. ``/traffic_manager``: its ``reserve`` service) asked
        before each direction for the next edge; empty: no traffic management (one robot).
    ~again_period (float, 0.1): with ``~traffic``, s between answers to the last post point again while
        the robot stands on it and no post point comes (its code out of view): a new destination or a
        refused edge is asked for again (traffic_gate.TrafficGate.again).
    ~robot (str, the innermost namespace: /fleet/mailbot2 -> mailbot2): this robot's name for the traffic manager.
    ~resume (str, ""): the destination, written by the node whenever it changes; a respawned node
        goes on with it, where one that started from nothing would answer direction(unknown,unknown)
        at the next post (the launch files set it to "" when they start, so that only a respawn resumes).
:Subscribes:
    postPoint (std_msgs/String): ``postPoint(CURRENT,PREVIOUS)`` from sensor_node.
    postFacing (std_msgs/String): ``facing(POST,DEG)`` from sensor_node, which way the robot faces on
        its first post (PREVIOUS unknown); a post point answered before it came is answered again.
    setDestination (std_msgs/String): a post name, e.g. ``post4``; one that is not a post (or not a
        name) is logged and the old destination stays.
:Publishes:
    perceptions (std_msgs/String): ``direction(DEST,DIR)`` for every post point,
        ``direction(unknown,unknown)`` before a destination is set; with ``~traffic``,
        ``direction(DEST,wait)`` while the manager holds the next edge or post for another robot.
"""
import threading

import rospy
from std_msgs.msg import String

from jasonpy.wire import WireError
from mailbot_common.node_main import run_node
from mailbot_perception.maps import MapError, default_map_path, load_map
from mailbot_perception.navigation import Navigator, UnknownPost, parse_post_point
from mailbot_perception.post_tracker import UNKNOWN
from mailbot_perception.traffic_gate import Grant, TrafficGate


class TrafficClient:
    """The gate's question as a call of the manager's `reserve` service; unreachable, the robot waits."""

    def __init__(self, manager: str, robot: str) -> None:
        from mailbot_perception.srv import Reserve
        self.robot = robot
        self.name = manager.rstrip("/") + "/reserve"
        self.proxy = rospy.ServiceProxy(self.name, Reserve)
        self.warned = False

    def __call__(self, at: str, nxt: str, destination: str) -> Grant:
        try:
            r = self.proxy(robot=self.robot, at=at, next=nxt, destination=destination)
        except (rospy.ServiceException, rospy.ROSException) as exc:
            if not self.warned:
                rospy.logwarn(f"navigator: traffic manager {self.name} unreachable ({exc}); waiting")
                self.warned = True
            return Grant(False, reason=f"traffic manager unreachable: {exc}")
        self.warned = False
        if r.error:
            rospy.logwarn(f"navigator: traffic manager refused {at} -> {nxt or '(stay)'}: {r.error}")
        return Grant(r.granted, r.next, tuple(r.route), r.reason)


class NavigatorNode:
    def __init__(self) -> None:
        self.nav = Navigator(load_map(rospy.get_param("~map", str(default_map_path()))))
        self.lock = threading.Lock()
        traffic = str(rospy.get_param("~traffic", ""))
        robot = str(rospy.get_param("~robot", rospy.get_namespace().strip("/").split("/")[-1] or "mailbot"))
        self.gate = TrafficGate(self.nav, TrafficClient(traffic, robot)) if traffic else None
        resumed = self._resume()   # before the first post point can come
        self.pub = rospy.Publisher("perceptions", String, queue_size=10)
        rospy.Subscriber("setDestination", String, self.on_destination, queue_size=10)
        rospy.Subscriber("postPoint", String, self.on_post_point, queue_size=10)
        rospy.Subscriber("postFacing", String, self.on_facing, queue_size=10)
        self.answered_blind = None   # the last post point, when it was answered without knowing the facing
        if self.gate is not None:
            period = float(rospy.get_param("~again_period", 0.1))
            if not period > 0:
                raise ValueError(f"~again_period must be > 0 s, not {period}")
            self.again_timer = rospy.Timer(rospy.Duration(period), self._again)
        rospy.loginfo(f"navigator: map '{self.nav.map.name}' with {len(self.nav.map.posts)} posts"
                      + (f"; robot {robot} asks {traffic} for each edge" if traffic else ""))
        if resumed:
            # last: rosout is latched, so a subscriber that connects late still gets this line
            rospy.loginfo(resumed)

    def _resume(self) -> str:
        """The destination of the navigator before this one, if any; what to log about it."""
        name = rospy.get_param("~resume", "")
        if not name:
            return ""
        try:
            self.nav.set_destination(str(name))
        except UnknownPost as exc:
            rospy.logwarn(f"navigator: ~resume not used: {exc}; no destination")
            return ""
        return f"navigator: resumed: destination {name}"

    def on_destination(self, msg: String) -> None:
        with self.lock:
            try:
                name = self.nav.on_destination(msg.data)
            except (WireError, UnknownPost) as exc:
                rospy.logwarn(f"setDestination: {exc}; keeping {self.nav.destination or 'no destination'}")
                return
        rospy.loginfo(f"destination: {name}")
        rospy.set_param("~resume", name)

    def on_facing(self, msg: String) -> None:
        with self.lock:
            try:
                self.nav.on_facing(msg.data)
            except (WireError, UnknownPost) as exc:
                rospy.logwarn(f"postFacing: {exc}; ignored")
                return
            again, self.answered_blind = self.answered_blind, None
        if again is not None:   # the topics are not ordered: the answer it came too late for is redone
            self.on_post_point(String(again))

    def _again(self, _event) -> None:
        try:
            with self.lock:
                answer = self.gate.again()
        except (WireError, UnknownPost) as exc:
            rospy.logwarn(f"postPoint (again): {exc}; no direction")
            return
        if answer is not None:
            self.pub.publish(String(answer.literal))

    def on_post_point(self, msg: String) -> None:
        try:
            with self.lock:
                answer = self.gate.on_post_point(msg.data) if self.gate else self.nav.on_post_point(msg.data)
                current, previous = parse_post_point(msg.data)
                blind = previous == UNKNOWN and not self.nav.knows_facing(current)
                self.answered_blind = msg.data if blind else None
            text = answer.literal
        except (WireError, UnknownPost) as exc:
            rospy.logwarn(f"postPoint: {exc}; no direction")
            return
        if answer.route:
            rospy.logdebug(f"route {' -> '.join(answer.route)}")
        self.pub.publish(String(text))


def main() -> None:
    run_node("navigator", NavigatorNode, refused=(MapError, ValueError))
