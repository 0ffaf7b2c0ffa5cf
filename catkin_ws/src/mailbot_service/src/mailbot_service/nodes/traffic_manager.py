"""ROS node `traffic_manager`: single-lane tapes shared by the fleet (mailbot_service.traffic on the graph).

Each robot's navigator (`~traffic:=/traffic_manager`) asks before it sends its agent a direction for
the next edge; a refusal reaches the agent as ``direction(DEST,wait)``. Deadlocks are broken here, by
a route round the held post or a back-off to a free one, given in the answer.

:ROS Parameters:
    ~map (str, maps/analogue.yaml): the map whose posts and edges are reserved.
    ~give_way_period (float, 5.0): s between repeats of an ask to give way that is still standing.
:Services:
    ~reserve (mailbot_service/Reserve): robot at post `at` asks for the edge to `next` and that post.
    ~release (mailbot_service/Release): everything a robot holds or waits for is freed.
:Publishes:
    ~events (std_msgs/String): one line per decision that is not a plain repeat: ``grant``, ``wait``,
        ``deadlock`` (broken or not), ``step_back`` (a waiter backs off for the robot parked on its next
        post, whose only way out passes the waiter's post), ``release``, ``refused``, ``give_way``.
    ~give_way (mailbot_service/GiveWay): a robot parked on another's way with no way round it is
        asked to move to a free post (the dispatcher, `~traffic`, sends it there when it is idle);
        said again every ~give_way_period s while it stands there and the other waits.
"""
import threading

import rospy
from std_msgs.msg import String

from mailbot_common.node_main import run_node
from mailbot_perception.maps import MapError, default_map_path, load_map
from mailbot_perception.srv import Release, ReleaseResponse, Reserve, ReserveResponse
from mailbot_service.msg import GiveWay
from mailbot_service.traffic import TrafficError, TrafficManager


class TrafficManagerNode:
    def __init__(self) -> None:
        self.core = TrafficManager(load_map(rospy.get_param("~map", str(default_map_path()))))
        self.lock = threading.Lock()
        self.last_reason = {}
        self.events = rospy.Publisher("~events", String, queue_size=100)
        self.give_ways = rospy.Publisher("~give_way", GiveWay, queue_size=100)
        period = float(rospy.get_param("~give_way_period", 5.0))
        if not period > 0:
            raise ValueError(f"~give_way_period must be > 0, not {period}")
        rospy.Timer(rospy.Duration(period), self._repeat_give_ways)
        rospy.Service("~reserve", Reserve, self._reserve)
        rospy.Service("~release", Release, self._release)
        rospy.loginfo(f"traffic_manager: map '{self.core.map.name}', {len(self.core.map.edges)} single-lane edges")

    def _event(self, text: str) -> None:
        rospy.loginfo(f"traffic_manager: {text}")
        self.events.publish(String(text))

    def _reserve(self, req) -> ReserveResponse:
        with self.lock:
            try:
                a = self.core.reserve(req.robot, req.at, req.next, req.destination)
            except TrafficError as err:
                self._event(f"refused {req.robot}: {err}")
                return ReserveResponse(granted=False, error=str(err), reason=str(err))
            # the same answer again (a waiting robot asks at every post point) is not news
            if self.last_reason.get(req.robot) != a.reason:
                self.last_reason[req.robot] = a.reason
                kind = ("deadlock" if a.deadlock else "step_back" if a.step_back
                        else "grant" if a.granted else "wait")
                self._event(f"{kind} {req.robot}: {a.reason}")
            for ask in self.core.take_give_ways():
                self._event(f"give_way {ask.robot}: {ask.reason}")
                self._publish(ask)
        return ReserveResponse(granted=a.granted, next=a.next, route=list(a.route), reason=a.reason, error="")

    def _publish(self, ask) -> None:
        self.give_ways.publish(GiveWay(robot=ask.robot, to=ask.to, waiter=ask.waiter, reason=ask.reason))

    def _repeat_give_ways(self, _event) -> None:
        with self.lock:
            for ask in self.core.standing_give_ways():
                self._publish(ask)

    def _release(self, req) -> ReleaseResponse:
        with self.lock:
            self.core.release(req.robot)
            self.last_reason.pop(req.robot, None)
        self._event(f"release {req.robot}")
        return ReleaseResponse(ok=True)


def main() -> None:
    run_node("traffic_manager", TrafficManagerNode, refused=(MapError, ValueError))
