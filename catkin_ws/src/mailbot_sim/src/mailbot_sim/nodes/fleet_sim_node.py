"""The simulator with several robots (`mailbot_sim` with `~robots` set): one world, one /clock.

Each robot has its own virtual Create 2 on its own pty, line sensor, camera, battery and start post
(mailbot_sim.fleet), and its topics under its namespace, as one robot's under `ROS_NAMESPACE`:

:ROS Parameters:
    ~robots (list or int): the fleet, e.g. `[{name: mailbot1, start: mailroom, battery: 0.9}, mailbot2]`
        or `3` (mailbot1..3). A robot not given a start begins on a free dock, then on another post;
        a bad entry stops the node with `~robots[i] (name): why`.
    ~starts (list, []), ~batteries (list, []): with a count, robot k's start post and charge ratio.
    ~link_dir (str, a new temp dir): each robot's stable pty link is `<link_dir>/<name>/create2`.
    ~battery (float, 0.8): the charge ratio of robots without one.
    The other parameters are the single robot's (sim_node), for every robot: ~map, ~rate_factor,
    ~line_flicker, ~qr_miss, ~seed (robot k's noise from it), ~floor_texture, ~line_hz, ~camera_hz,
    ~tf_hz, ~clock_step, ~max_tick_hz, ~paused (and the ~unpause, ~pause services), ~drain_factor,
    ~charge_factor, ~capacity_mah, ~dock_radius, ~dock_time, ~hazards.

:Subscribes:
    /NAME/odom (nav_msgs/Odometry): each robot's create_driver odometry (run it with odom_frame
        NAME/odom, base_frame NAME/base_footprint).

:Publishes:
    /clock (rosgraph_msgs/Clock): simulated time, one for the whole fleet.
    /NAME/line_sensor/raw, /NAME/camera/image_raw: each robot's sensors.
    tf map -> NAME/odom: each robot's true pose through its odometry (as sim.launch's tf_via_odom).
    /NAME/create_driver/dev (param): the robot's pty.
    sim/collisions (std_msgs/String, latched): JSON {t, a, b, distance, count} for each collision.
"""
from __future__ import annotations

import json
import math
import os
import tempfile
from typing import Dict, List

import rospy
import tf2_ros
import yaml
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image
from std_msgs.msg import String, UInt8MultiArray

from create_driver.odometry import Pose2D
from create_driver.virtual_create import VirtualCreate
from mailbot_perception.maps import default_map_path, load_map

from mailbot_sim.fleet import Contact, FleetSimulation, parse_robots, robot_seed
from mailbot_sim.hazards import parse_hazards
from mailbot_sim.kinematics import OdomAlignment, Pose
from mailbot_sim.nodes.sim_params import PacedTicks, battery_model, rate_factor, sim_config
from mailbot_sim.sim import SimConfig, next_tick
from mailbot_sim.world import World


def _list(value) -> list:
    """A list parameter, also given as YAML text (a launch file's arg)."""
    if isinstance(value, str):
        value = yaml.safe_load(value) if value.strip() else []
    if not isinstance(value, (list, tuple)):
        raise ValueError(f"expected a list, not {value!r}")
    return list(value)


class _RobotTopics:
    """One robot's publishers, messages and odometry alignment."""

    def __init__(self, name: str, config: SimConfig, frame_id: str) -> None:
        self.name = name
        self.line_pub = rospy.Publisher(f"/{name}/line_sensor/raw", UInt8MultiArray, queue_size=10)
        self.image_pub = rospy.Publisher(f"/{name}/camera/image_raw", Image, queue_size=2)
        self.line_msg = UInt8MultiArray()
        self.image = Image(height=config.camera.height, width=config.camera.width, encoding="mono8",
                           is_bigendian=0, step=config.camera.width)
        self.image.header.frame_id = f"{name}/camera"
        self.transform = TransformStamped()
        self.transform.header.frame_id = frame_id
        self.transform.child_frame_id = f"{name}/odom"
        self.alignment = OdomAlignment()
        self.map_odom = None
        self.true_pose = None
        rospy.Subscriber(f"/{name}/odom", Odometry, self._on_odom, queue_size=1)

    def _on_odom(self, msg: Odometry) -> None:
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        if self.true_pose is not None:
            self.map_odom = self.alignment.update(self.true_pose, Pose(p.x, p.y, 2.0 * math.atan2(q.z, q.w)))


class FleetSimNode:
    """Owns the FleetSimulation and its VirtualCreates; paces sim time against the wall clock."""

    def __init__(self) -> None:
        self.map = load_map(rospy.get_param("~map", str(default_map_path())))
        self.config = sim_config()
        self.rate_factor = rate_factor()
        robots = rospy.get_param("~robots")
        if isinstance(robots, str):
            robots = yaml.safe_load(robots)
        entries = parse_robots(robots, self.map, float(rospy.get_param("~battery", 0.8)),
                               _list(rospy.get_param("~starts", [])), _list(rospy.get_param("~batteries", [])))
        link_dir = rospy.get_param("~link_dir", "") or tempfile.mkdtemp(prefix="mailbot_fleet_")
        world = World(self.map)
        self.creates: Dict[str, VirtualCreate] = {}
        members = []
        try:
            for k, e in enumerate(entries):
                start = world.start_pose(e.start)
                os.makedirs(os.path.join(link_dir, e.name), exist_ok=True)
                vc = VirtualCreate(charge_ratio=e.battery, docked=e.docked, battery=battery_model(),
                                   auto_dock_s=None, pose=Pose2D(start.x, start.y, start.yaw),
                                   link_dir=os.path.join(link_dir, e.name), seed=robot_seed(self.config.seed, k))
                self.creates[e.name] = vc
                members.append((e.name, vc, start))
        except BaseException:
            self.close()
            raise
        hazards = rospy.get_param("~hazards", [])
        if isinstance(hazards, str):
            hazards = yaml.safe_load(hazards)
        self.collision_pub = rospy.Publisher("sim/collisions", String, queue_size=20, latch=True)
        self.fleet = FleetSimulation(self.map, members, self.config, parse_hazards(hazards, self.map),
                                     log=lambda m: rospy.logwarn(f"mailbot_sim: {m}"))
        frame_id = rospy.get_param("~frame_id", "map")
        self.topics = {e.name: _RobotTopics(e.name, self.config, frame_id) for e in entries}
        self.tf = tf2_ros.TransformBroadcaster()
        self.tf_period = 1.0 / float(rospy.get_param("~tf_hz", 20.0))
        self.ticks = PacedTicks(self.rate_factor)
        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.clock_msg = Clock()
        self._next_tf = 0.0
        for e in entries:
            vc = self.creates[e.name]
            vc.start(physics=False)
            rospy.set_param(f"/{e.name}/create_driver/dev", vc.port)
            rospy.loginfo(f"mailbot_sim: {e.name} on {e.start}, battery {vc.charge_ratio:.2f}, "
                          f"Create 2 on {vc.port} (link {link_dir}/{e.name}/create2)")
        rospy.loginfo(f"mailbot_sim: map {self.map.path}, {len(entries)} robots, x{self.rate_factor:g}")

    def run(self) -> None:
        self.ticks.run(self.tick, self.say_time)

    def say_time(self) -> None:
        """/clock: the sim's time now (each tick, and while paused)."""
        self.clock_msg.clock = rospy.Time.from_sec(self.fleet.time)
        self.clock_pub.publish(self.clock_msg)

    def tick(self) -> None:
        samples, contacts = self.fleet.step(self.ticks.tick_sim)
        self.say_time()
        stamp = self.clock_msg.clock
        for name, out in samples.items():
            t = self.topics[name]
            t.true_pose = self.fleet.sims[name].pose
            if out.line is not None:
                t.line_msg.data = bytes(out.line)
                t.line_pub.publish(t.line_msg)
            if out.frame is not None:
                t.image.header.stamp = stamp
                t.image.data = out.frame.tobytes()
                t.image_pub.publish(t.image)
            if out.docked_changed:
                vc = self.creates[name]
                rospy.loginfo(f"mailbot_sim: {name} {'docked' if vc.docked else 'undocked'} at "
                              f"t={self.fleet.time:.1f} s, charge {vc.charge_ratio:.3f}")
        for c in contacts:
            self._report(c)
        if self.fleet.time + 1e-9 >= self._next_tf:
            self._next_tf = next_tick(self._next_tf, self.tf_period, self.fleet.time)
            self.publish_tf(stamp)

    def _report(self, c: Contact) -> None:
        self.collision_pub.publish(String(json.dumps({"t": round(c.t, 3), "a": c.a, "b": c.b,
                                                      "distance": round(c.distance, 3),
                                                      "count": self.fleet.contacts.count})))

    def publish_tf(self, stamp: rospy.Time) -> None:
        transforms: List[TransformStamped] = []
        for name, t in self.topics.items():
            pose = t.map_odom or self.fleet.sims[name].pose   # before the driver's first odom: odom is the start
            tr = t.transform
            tr.header.stamp = stamp
            tr.transform.translation.x, tr.transform.translation.y = pose.x, pose.y
            tr.transform.rotation.z, tr.transform.rotation.w = math.sin(pose.yaw / 2), math.cos(pose.yaw / 2)
            transforms.append(tr)
        self.tf.sendTransform(transforms)

    def close(self) -> None:
        for vc in self.creates.values():
            vc.close()
