"""ROS node `server`: the mail service on the web (mailbot_web.app) under uvicorn, fed from the graph.

:ROS Parameters:
    ~host (str, 127.0.0.1), ~port (int, 8080): where it listens (0.0.0.0 for the campus network).
    ~dispatcher (str, /dispatcher): the dispatcher node; its services take requests and cancels.
    ~robots (list of str, the dispatcher's ~robots, else [mailbot1]): robot R's graph is in namespace /R.
    ~map (str, the dispatcher's ~map, else maps/analogue.yaml): the map drawn on the pages.
    ~users_db (str, users.db beside the dispatcher's ~db): the users file (`rosrun mailbot_web adduser`).
    ~rate_limit (str, 10/60): new requests per user: COUNT/SECONDS.
    ~pose_rate (float, 4.0): Hz at which the robots' poses are looked up and sent to the pages.
    ~map_frame (str, map), ~base_frame (str, {robot}/base_footprint; "{robot}" is the robot's name): a
        fleet of one robot whose frames have no prefix is looked up at base_footprint too.
    ~base_frames (dict, {}): robot -> its base frame, for robots whose frame is not the pattern's.
    ~secure_cookies (bool, false): true behind TLS.
:Subscribes:
    DISPATCHER/request_states (mailbot_service/RequestStates), /R/battery/charge_ratio (std_msgs/Float32),
    /R/postPoint, /R/outbox, /R/reasoner/mind (std_msgs/String), tf (map -> base frame).
:Publishes:
    /R/reasoner/mind_request (std_msgs/String): asks for a whole mind until one came.
"""
from __future__ import annotations

import math
import os
import socket
import threading
import time
from pathlib import Path
from typing import Dict, List

import rospy
import tf2_ros
import uvicorn
from std_msgs.msg import Float32, String

from jasonpy import MessageError
from jasonpy.mind import render_text
from mailbot_agent.mind import MindMessageError, MindTrack
from mailbot_agent.progress import DETAIL, describe_message
from mailbot_common.node_main import run_node, until_stopped
from mailbot_perception.maps import MapError, default_map_path, load_map
from mailbot_perception.navigation import parse_post_point
from mailbot_service.model import ServiceError
from mailbot_service.msg import RequestStates
from mailbot_service.srv import Cancel, List as ListSrv, Request as RequestSrv
from mailbot_web.app import WebConfig, create_app
from mailbot_web.hub import LiveHub
from mailbot_web.ratelimit import RateLimit, parse_rate
from mailbot_web.users import UserError, UserStore
from mailbot_web.views import RequestView, request_view

SERVICE_TIMEOUT_S = 15.0
MIND_ASK_S = 3.0


def _yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _names(value) -> List[str]:
    if isinstance(value, str):
        return [s for s in value.replace(",", " ").replace("[", " ").replace("]", " ").split() if s]
    return [str(v) for v in value]


class RosDispatch:
    """The dispatcher's services, as the app's `Dispatch`."""

    def __init__(self, dispatcher: str) -> None:
        self.request_srv = rospy.ServiceProxy(f"{dispatcher}/request", RequestSrv, persistent=False)
        self.cancel_srv = rospy.ServiceProxy(f"{dispatcher}/cancel", Cancel, persistent=False)
        self.list_srv = rospy.ServiceProxy(f"{dispatcher}/list", ListSrv, persistent=False)
        self.dispatcher = dispatcher

    def _call(self, proxy, *args):
        try:
            proxy.wait_for_service(SERVICE_TIMEOUT_S)
            answer = proxy(*args)
        except (rospy.ROSException, rospy.ServiceException) as err:
            raise TimeoutError(f"no dispatcher answers at {proxy.resolved_name} ({err})") from None
        if not answer.ok:
            raise ServiceError(answer.error)
        return answer

    def request(self, sender: str, receiver: str, requester: str, urgent: bool) -> RequestView:
        return request_view(self._call(self.request_srv, sender, receiver, requester, urgent).request)

    def cancel(self, rid: int, requester: str) -> RequestView:
        return request_view(self._call(self.cancel_srv, rid, requester).request)

    def all(self) -> List[RequestView]:
        return [request_view(r) for r in self._call(self.list_srv, []).requests]


class WebNode:
    def __init__(self) -> None:
        dispatcher = rospy.resolve_name(str(rospy.get_param("~dispatcher", "/dispatcher")))
        self.robots = _names(rospy.get_param("~robots", rospy.get_param(f"{dispatcher}/robots", ["mailbot1"])))
        if not self.robots:
            raise ValueError("~robots: the fleet is empty")
        world = load_map(str(rospy.get_param("~map", rospy.get_param(f"{dispatcher}/map", str(default_map_path())))))
        self.host = str(rospy.get_param("~host", "127.0.0.1"))
        self.port = int(rospy.get_param("~port", 8080))
        self._check_port()
        users_db = rospy.get_param("~users_db", "") or default_users_db(rospy.get_param(f"{dispatcher}/db", ""))
        rate = parse_rate(str(rospy.get_param("~rate_limit", "10/60")))
        self.pose_period = 1.0 / float(rospy.get_param("~pose_rate", 4.0))
        self.map_frame = str(rospy.get_param("~map_frame", "map"))
        self.base_frame = str(rospy.get_param("~base_frame", "{robot}/base_footprint"))
        self.base_frames = rospy.get_param("~base_frames", {}) or {}
        if not isinstance(self.base_frames, dict):
            raise ValueError(f"~base_frames must be a mapping robot -> frame, not {self.base_frames!r}")
        if "{robot}" not in self.base_frame and len(self.robots) > 1:
            raise ValueError(f"~base_frame {self.base_frame!r} must contain {{robot}}: the fleet has "
                             f"{len(self.robots)} robots, each with its own frame")
        self.users = UserStore(users_db)
        self.hub = LiveHub(self.robots)
        self.dispatch = RosDispatch(dispatcher)
        self.config = WebConfig(rate, RateLimit(10, 60.0), bool(rospy.get_param("~secure_cookies", False)))
        self.app = create_app(self.users, self.dispatch, self.hub, world, self.config)
        self.tracks: Dict[str, MindTrack] = {r: MindTrack() for r in self.robots}
        self.mind_asked: Dict[str, float] = {}
        self.tf = tf2_ros.Buffer(cache_time=rospy.Duration(10))
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self.mind_requests = {}
        rospy.Subscriber(f"{dispatcher}/request_states", RequestStates, self._on_states, queue_size=100)
        for r in self.robots:
            rospy.Subscriber(f"/{r}/battery/charge_ratio", Float32, self._on_battery, r, queue_size=1)
            rospy.Subscriber(f"/{r}/postPoint", String, self._on_post, r, queue_size=10)
            rospy.Subscriber(f"/{r}/outbox", String, self._on_outbox, r, queue_size=50)
            rospy.Subscriber(f"/{r}/reasoner/mind", String, self._on_mind, r, queue_size=50)
            self.mind_requests[r] = rospy.Publisher(f"/{r}/reasoner/mind_request", String, queue_size=1)
        self.loaded = False
        threading.Thread(target=self._load, name="load-requests", daemon=True).start()
        self.server = uvicorn.Server(uvicorn.Config(self.app, host=self.host, port=self.port, log_level="warning",
                                                    timeout_graceful_shutdown=2, access_log=False))
        self.thread = threading.Thread(target=self.server.run, name="uvicorn", daemon=True)
        self.thread.start()
        rospy.loginfo(f"server: http://{self.host}:{self.port}/ (users {users_db}; fleet {', '.join(self.robots)}; "
                      f"map {world.name})")

    def _check_port(self) -> None:
        with socket.socket(socket.AF_INET6 if ":" in self.host else socket.AF_INET) as s:
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                s.bind((self.host, self.port))
            except OSError as err:
                raise ValueError(f"cannot listen on {self.host}:{self.port} (~host, ~port): {err.strerror}") from None

    # -- the dispatcher's requests ----------------------------------------------------------------
    def _load(self) -> None:
        # the latched topic has the open requests; the finished ones (history) only the list service has
        while not rospy.core.is_shutdown_requested() and not self.loaded:
            try:
                for v in self.dispatch.all():
                    self.hub.put_request(v)
                self.loaded = True
            except (TimeoutError, ServiceError) as err:
                rospy.logwarn_throttle(30, f"server: cannot list the requests yet: {err}")
                time.sleep(1.0)

    def _on_states(self, msg) -> None:
        for r in msg.requests:
            self.hub.put_request(request_view(r))

    # -- the robots -------------------------------------------------------------------------------
    def _on_battery(self, msg, robot: str) -> None:
        self.hub.put_robot(robot, battery=round(min(1.0, max(0.0, float(msg.data))), 3), seen=time.time())

    def _on_post(self, msg, robot: str) -> None:
        try:
            current, _ = parse_post_point(msg.data)
        except ValueError as err:
            rospy.logwarn_throttle(10, f"server: /{robot}/postPoint: {err}")
            return
        self.hub.put_robot(robot, post=current, seen=time.time())

    def _on_outbox(self, msg, robot: str) -> None:
        try:
            progress = describe_message(msg.data)
        except (MessageError, ValueError) as err:
            rospy.logwarn_throttle(10, f"server: /{robot}/outbox: {err}")
            return
        if progress.level != DETAIL:
            self.hub.put_robot(robot, state=progress.text, seen=time.time())

    def _on_mind(self, msg, robot: str) -> None:
        track = self.tracks[robot]
        try:
            if track.feed(msg.data):
                self.hub.put_mind(robot, render_text(track.mind))
        except MindMessageError as err:
            rospy.logwarn_throttle(10, f"server: /{robot}/reasoner/mind: {err}")

    def step(self) -> None:
        now = time.time()
        for r in self.robots:
            t = self._pose(r)
            if t is not None:
                v = t.transform.translation
                self.hub.put_robot(r, x=round(v.x, 3), y=round(v.y, 3), yaw=round(_yaw(t.transform.rotation), 3),
                                  stamp=t.header.stamp.to_sec())
            if self.tracks[r].mind is None and now - self.mind_asked.get(r, 0.0) > MIND_ASK_S:
                self.mind_asked[r] = now
                if self.mind_requests[r].get_num_connections() > 0:
                    self.mind_requests[r].publish(String(f"{rospy.get_name()}-{int(now)}"))
        self.hub.flush_robots()
        self.hub.check_late(now, self.config.late_after_s)
        if not self.thread.is_alive():
            raise SystemExit("server: the web server stopped")
        time.sleep(self.pose_period)

    def _pose(self, robot: str):
        frames = [str(self.base_frames.get(robot) or self.base_frame.replace("{robot}", robot))]
        if len(self.robots) == 1:
            frames.append("base_footprint")   # one robot's graph, frames without a prefix (sim.launch)
        for frame in frames:
            try:
                return self.tf.lookup_transform(self.map_frame, frame, rospy.Time(0))
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
                continue
        return None

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(5.0)
        self.users.close()


def default_users_db(dispatcher_db: str = "") -> str:
    if dispatcher_db:
        return str(Path(dispatcher_db).with_name("users.db"))
    home = os.environ.get("ROS_HOME", str(Path.home() / ".ros"))
    return str(Path(home) / "mailbot_service" / "users.db")


def _spin(node: WebNode) -> None:
    try:
        until_stopped(node.step)   # wall time: under /use_sim_time the clock may not run yet
    finally:
        node.stop()


def main() -> None:
    run_node("server", WebNode, _spin, refused=(ValueError, MapError, UserError))
