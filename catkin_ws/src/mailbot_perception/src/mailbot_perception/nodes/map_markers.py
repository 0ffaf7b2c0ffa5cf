"""ROS node: the map for rviz (posts, names, edges, docks), the current post, destination and route.

:ROS Parameters:
    ~map (str, maps/analogue.yaml): the map to draw.
    ~frame_id (str, "map"): frame of every marker and of the route.
    ~post_size (float, 0.2): diameter of a post's sphere, m; the rest scales with it.
:Subscribes:
    postPoint (std_msgs/String): ``postPoint(CURRENT,PREVIOUS)``; CURRENT is highlighted.
    setDestination (std_msgs/String): the destination post, highlighted; the route is planned to it.
:Publishes:
    map_markers (visualization_msgs/MarkerArray, latched): the whole picture, republished on change.
    route (nav_msgs/Path, latched): the A* route from the current post to the destination, along the tape.
"""
import threading
from typing import Optional

import rospy
from geometry_msgs.msg import Point, PoseStamped
from nav_msgs.msg import Path
from std_msgs.msg import ColorRGBA, String
from visualization_msgs.msg import Marker, MarkerArray

from jasonpy.wire import WireError
from mailbot_common.node_main import run_node
from mailbot_perception.maps import MapError, default_map_path, load_map
from mailbot_perception.markers import CUBE, LINE_LIST, SPHERE, TEXT_VIEW_FACING, MarkerSpec, map_markers
from mailbot_perception.navigation import parse_destination, parse_post_point, plan_route, route_points

_TYPES = {SPHERE: Marker.SPHERE, CUBE: Marker.CUBE, LINE_LIST: Marker.LINE_LIST,
          TEXT_VIEW_FACING: Marker.TEXT_VIEW_FACING}


def to_marker(spec: MarkerSpec, frame_id: str, stamp) -> Marker:
    m = Marker()
    m.header.frame_id, m.header.stamp = frame_id, stamp
    m.ns, m.id, m.type, m.action = spec.ns, spec.id, _TYPES[spec.kind], Marker.ADD
    m.pose.position.x, m.pose.position.y, m.pose.position.z = spec.position[0], spec.position[1], spec.z
    m.pose.orientation.w = 1.0
    m.scale.x, m.scale.y, m.scale.z = spec.scale
    m.color = ColorRGBA(*spec.colour)
    m.points = [Point(x, y, 0.0) for x, y in spec.points]
    m.text = spec.text
    return m


class MapMarkersNode:
    def __init__(self) -> None:
        self.map = load_map(rospy.get_param("~map", str(default_map_path())))
        self.frame_id = rospy.get_param("~frame_id", "map")
        self.post_size = float(rospy.get_param("~post_size", 0.2))
        self.current: Optional[str] = None
        self.destination: Optional[str] = None
        self.lock = threading.Lock()
        self.markers_pub = rospy.Publisher("map_markers", MarkerArray, queue_size=1, latch=True)
        self.route_pub = rospy.Publisher("route", Path, queue_size=1, latch=True)
        rospy.Subscriber("postPoint", String, self.on_post_point, queue_size=10)
        rospy.Subscriber("setDestination", String, self.on_destination, queue_size=10)
        self.publish()

    def _post_of(self, topic: str, text: str, parse, refused: str = "") -> Optional[str]:
        """The post a message names, or None (logged) when it names none of this map's."""
        try:
            name = parse(text)
        except WireError as exc:
            rospy.logwarn(f"{topic}: {exc}{refused}")
            return None
        if name not in self.map.posts:
            rospy.logwarn(f"{topic}: '{name}' is not a post of map '{self.map.name}'{refused}")
            return None
        return name

    def on_post_point(self, msg: String) -> None:
        current = self._post_of("postPoint", msg.data, lambda text: parse_post_point(text)[0])
        if current is None:
            return
        with self.lock:
            changed, self.current = current != self.current, current
        if changed:
            self.publish()

    def on_destination(self, msg: String) -> None:
        name = self._post_of("setDestination", msg.data, parse_destination, "; not shown")
        if name is None:
            return
        with self.lock:
            self.destination = name
        self.publish()

    def publish(self) -> None:
        with self.lock:
            current, destination = self.current, self.destination
        stamp = rospy.Time.now()
        clear = Marker(action=Marker.DELETEALL)
        clear.header.frame_id = self.frame_id
        specs = map_markers(self.map, current, destination, self.post_size)
        self.markers_pub.publish(MarkerArray([clear] + [to_marker(s, self.frame_id, stamp) for s in specs]))
        path = Path()
        path.header.frame_id, path.header.stamp = self.frame_id, stamp
        if current and destination:
            for x, y in route_points(self.map, plan_route(self.map, current, destination)):
                pose = PoseStamped()
                pose.header = path.header
                pose.pose.position.x, pose.pose.position.y = x, y
                pose.pose.orientation.w = 1.0
                path.poses.append(pose)
        self.route_pub.publish(path)


def main() -> None:
    run_node("map_markers", MapMarkersNode, refused=(MapError,))
