"""ROS wrapper of the simulator: a virtual Create 2 on a pty, line sensor, camera, tf and /clock.

With `~robots`, it simulates several robots in one world (mailbot_sim.nodes.fleet_sim_node).
Start it first (it owns /clock), then create_driver with `~dev` from the parameter it sets
(or with `_dev:=<link_dir>/create2` when `~link_dir` is given: the driver retries until the port exists).
Every other node runs with `/use_sim_time` true.

:ROS Parameters:
    ~map (str, maps/analogue.yaml): the world's map file.
    ~start (str, first post of the map): post the robot starts on, heading along its first edge.
    ~x, ~y, ~yaw (float, unset): explicit start pose (metres, radians); override ~start when all given.
    ~battery (float, 0.8): initial charge ratio.
    ~docked (bool, false): start on the charging contacts.
    ~rate_factor (float, 1.0): sim seconds per wall second.
    ~paused (bool, false): sim time stands at 0 (/clock says so every 0.1 s wall) until ~unpause is
        called: a run whose nodes take seconds to start loses no sim time (no battery) to them.
    ~line_flicker (float, 0.0): probability that a line-sensor diode reads the wrong way, per sample.
    ~qr_miss (float, 0.0): probability that a frame with a code in view comes out unreadable.
    ~seed (int, 0): random seed of the noise and the floor texture.
    ~floor_texture (bool, true): false renders a plain floor, so frames compress well (small bags).
    ~line_hz (float, 20.0), ~camera_hz (float, 10.0), ~tf_hz (float, 20.0): sim-time publish rates.
    ~clock_step (float, 0.01): sim seconds per /clock tick (coarser when ~max_tick_hz caps it).
    ~max_tick_hz (float, 500.0): most wall-clock ticks per second (bounds /clock traffic).
    ~drain_factor (float, 1.0), ~charge_factor (float, 1.0): scale the virtual battery's draw and
        charge currents (speed up a battery story without changing the robot's motion).
    ~capacity_mah (float, 2696.0): battery capacity.
    ~dock_radius (float, 0.3), ~dock_time (float, 1.0): Seek Dock docks within this distance of the
        map's dock post after this many sim seconds.
    ~hazards (list or YAML text, []): obstacles on the tape, cliff edges, lifts (mailbot_sim.hazards);
        a bad entry stops the node with `~hazards[i] (kind): why`.
    ~dev_param (str, "create_driver/dev"): parameter the pty's path is written to.
    ~link_dir (str, a new temp dir): directory of the pty's stable link `create2`.
    ~frame_id (str, "map"), ~base_frame (str, "base_footprint"), ~camera_frame (str, "camera").
    ~tf_via_odom (bool, false): false: publish map -> base_footprint (run create_driver with
        `publish_tf: false`, a frame has one parent); true: keep create_driver's odom -> base_footprint
        and publish map -> odom so that the chain gives the true pose (odom drift shows as map -> odom).

:Services:
    ~unpause, ~pause (std_srvs/Empty): let sim time run, stop it (Gazebo's unpause_physics, pause_physics).

:Subscribes:
    odom (nav_msgs/Odometry): create_driver's odometry, only with ~tf_via_odom.
    sim/fault (std_msgs/String): a fault from now on, `{kind: cable|camera, lasts: SIM_SECONDS}`
        (mailbot_sim.fault_hook): the serial cable pulled, or no camera frames; a bad one is logged.
    (The robot itself is commanded through its serial port, as the real one.)

:Publishes:
    /clock (rosgraph_msgs/Clock): simulated time.
    line_sensor/raw (std_msgs/UInt8MultiArray): [left, centre, right], 0 = tape under the diode.
    camera/image_raw (sensor_msgs/Image): mono8 320x240, the QR code of a post in view drawn.
    tf map -> base_footprint (or map -> odom with ~tf_via_odom): the true pose.
    sim/hazards (std_msgs/String, latched): JSON each time what the robot's hazard sensors see
        changes: t, bump, light, cliffs, lifted, and forward_commands_over_cliff (Drive Direct
        commands with a forward part that reached the wheels while the robot had reported a cliff).
"""
from __future__ import annotations

import json
import math
import os

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image
import yaml
from std_msgs.msg import String, UInt8MultiArray

from create_driver.odometry import Pose2D
from create_driver.virtual_create import VirtualCreate
from mailbot_common.node_main import run_node
from mailbot_perception.maps import MapError, default_map_path, load_map

from mailbot_sim.fault_hook import FaultRequestError, FaultSchedule, parse_fault_request
from mailbot_sim.hazards import parse_hazards
from mailbot_sim.kinematics import OdomAlignment, Pose
from mailbot_sim.nodes.sim_params import PacedTicks, battery_model, rate_factor, sim_config
from mailbot_sim.sim import Simulation, next_tick
from mailbot_sim.world import World


def _start_pose(world: World) -> Pose:
    xyz = [rospy.get_param(f"~{k}", None) for k in ("x", "y", "yaw")]
    if all(v is not None for v in xyz):
        return Pose(float(xyz[0]), float(xyz[1]), float(xyz[2]))
    if any(v is not None for v in xyz):
        rospy.logwarn("~x, ~y and ~yaw must be given together; using ~start")
    return world.start_pose(str(rospy.get_param("~start", next(iter(world.map.posts)))))


class SimNode:
    """Owns the Simulation and its VirtualCreate; paces sim time against the wall clock."""

    def __init__(self) -> None:
        path = rospy.get_param("~map", str(default_map_path()))
        self.map = load_map(path)
        self.config = sim_config()
        self.rate_factor = rate_factor()
        start = _start_pose(World(self.map))
        link_dir = rospy.get_param("~link_dir", "") or None
        if link_dir:
            os.makedirs(link_dir, exist_ok=True)
        self.robot = VirtualCreate(charge_ratio=float(rospy.get_param("~battery", 0.8)),
                                   docked=bool(rospy.get_param("~docked", False)),
                                   battery=battery_model(), auto_dock_s=None,
                                   pose=Pose2D(start.x, start.y, start.yaw),
                                   link_dir=link_dir,
                                   seed=self.config.seed)
        hazards = rospy.get_param("~hazards", [])
        if isinstance(hazards, str):
            hazards = yaml.safe_load(hazards)
        self.sim = Simulation(self.map, self.robot, start, self.config, parse_hazards(hazards, self.map))
        self.hazard_pub = rospy.Publisher("sim/hazards", String, queue_size=20, latch=True)
        self._hazard_report = ""
        self.frame_id = rospy.get_param("~frame_id", "map")
        self.base_frame = rospy.get_param("~base_frame", "base_footprint")
        self.tf_period = 1.0 / float(rospy.get_param("~tf_hz", 20.0))
        self.ticks = PacedTicks(self.rate_factor)

        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.line_pub = rospy.Publisher("line_sensor/raw", UInt8MultiArray, queue_size=10)
        self.image_pub = rospy.Publisher("camera/image_raw", Image, queue_size=2)
        self.tf = tf2_ros.TransformBroadcaster()
        self.clock_msg = Clock()
        self.line_msg = UInt8MultiArray()
        self.image = Image(height=self.config.camera.height, width=self.config.camera.width,
                           encoding="mono8", is_bigendian=0, step=self.config.camera.width)
        self.image.header.frame_id = rospy.get_param("~camera_frame", "camera")
        self.transform = TransformStamped()
        self.transform.header.frame_id = self.frame_id
        self.transform.child_frame_id = self.base_frame
        self.alignment: OdomAlignment | None = None
        self.map_odom: Pose | None = None
        if bool(rospy.get_param("~tf_via_odom", False)):
            self.alignment = OdomAlignment()
            self.transform.child_frame_id = rospy.get_param("~odom_frame", "odom")
            rospy.Subscriber("odom", Odometry, self._on_odom, queue_size=1)
        self._next_tf = 0.0
        self.faults = FaultSchedule()
        self._fault_requests: list = []   # from the subscriber's thread, started by tick() in sim time
        rospy.Subscriber("sim/fault", String, self._on_fault, queue_size=10)

        self.robot.start(physics=False)   # serial I/O on its own thread; physics from our step()
        dev_param = rospy.get_param("~dev_param", "create_driver/dev")
        rospy.set_param(dev_param, self.robot.port)
        rospy.loginfo(f"mailbot_sim: map {self.map.path} ({len(self.map.posts)} posts), start "
                      f"({start.x:.2f}, {start.y:.2f}, {math.degrees(start.yaw):.0f} deg), "
                      f"battery {self.robot.charge_ratio:.2f}, x{self.rate_factor:g}; "
                      f"Create 2 on {self.robot.port} (param {rospy.resolve_name(dev_param)})")

    def run(self) -> None:
        self.ticks.run(self.tick, self.say_time)

    def say_time(self) -> None:
        """/clock: the sim's time now (each tick, and while paused)."""
        self.clock_msg.clock = rospy.Time.from_sec(self.sim.time)
        self.clock_pub.publish(self.clock_msg)

    def _on_fault(self, msg: String) -> None:
        try:
            self._fault_requests.append(parse_fault_request(msg.data))
        except FaultRequestError as exc:
            rospy.logerr(f"mailbot_sim: sim/fault refused: {exc}")

    def _apply_faults(self) -> None:
        while self._fault_requests:
            request = self._fault_requests.pop(0)
            self.faults.start(request, self.sim.time)
            rospy.logwarn(f"mailbot_sim: fault at t={self.sim.time:.2f} s: {request.kind} for {request.lasts:g} s")
        for kind, on in self.faults.changes(self.sim.time):
            if kind == "cable":
                (self.robot.pull_link if on else self.robot.restore_link)()
            what = {("cable", True): "serial cable pulled", ("cable", False): "serial cable plugged back in",
                    ("camera", True): "camera gone: no frames", ("camera", False): "camera back"}[kind, on]
            rospy.logwarn(f"mailbot_sim: t={self.sim.time:.2f} s {what}")

    def tick(self) -> None:
        self._apply_faults()
        out = self.sim.step(self.ticks.tick_sim)
        self.say_time()
        stamp = self.clock_msg.clock
        if out.line is not None:
            self.line_msg.data = bytes(out.line)
            self.line_pub.publish(self.line_msg)
        if out.frame is not None and self.faults.camera_gives_frame(self.sim.time):
            self.image.header.stamp = stamp
            self.image.data = out.frame.tobytes()
            self.image_pub.publish(self.image)
        if self.sim.hazards:
            self._report_hazards()
        if out.docked_changed:
            rospy.loginfo(f"mailbot_sim: {'docked' if self.robot.docked else 'undocked'} at "
                          f"t={self.sim.time:.1f} s, charge {self.robot.charge_ratio:.3f}")
        if self.sim.time + 1e-9 >= self._next_tf:
            # on the period's grid, as the sensors: from this tick, ticks coarser than the
            # period (x10: 20 ms) stretched the 50 ms tf period to 60 ms
            self._next_tf = next_tick(self._next_tf, self.tf_period, self.sim.time)
            self.publish_tf(stamp)

    def _report_hazards(self) -> None:
        s = self.sim.sensed
        state = {"bump": [s.bump_left, s.bump_right], "light": s.light_bits, "cliffs": list(s.cliffs),
                 "lifted": s.lifted, "forward_commands_over_cliff": self.robot.forward_commands_over_cliff}
        report = json.dumps(state)
        if report != self._hazard_report:
            self._hazard_report = report
            self.hazard_pub.publish(String(json.dumps(dict(state, t=round(self.sim.time, 3)))))
            rospy.loginfo(f"mailbot_sim: t={self.sim.time:.2f} s hazards {report}")

    def _on_odom(self, msg: Odometry) -> None:
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        self.map_odom = self.alignment.update(self.sim.pose, Pose(p.x, p.y, 2.0 * math.atan2(q.z, q.w)))

    def publish_tf(self, stamp: rospy.Time) -> None:
        if self.alignment is None:
            pose = self.sim.pose
        else:  # before the driver's first odom, odom is where the robot stands
            pose = self.map_odom or self.sim.pose
        t = self.transform
        t.header.stamp = stamp
        t.transform.translation.x, t.transform.translation.y = pose.x, pose.y
        t.transform.rotation.z, t.transform.rotation.w = math.sin(pose.yaw / 2), math.cos(pose.yaw / 2)
        self.tf.sendTransform(t)

    def close(self) -> None:
        self.robot.close()


def _build():
    # with ~robots, several robots in one world (fleet_sim_node); without, the one robot as always
    if rospy.has_param("~robots"):
        from mailbot_sim.nodes.fleet_sim_node import FleetSimNode
        return FleetSimNode()
    return SimNode()


def _spin(node: SimNode) -> None:
    try:
        node.run()
    finally:
        node.close()


def main() -> None:
    run_node("mailbot_sim", _build, _spin, refused=(MapError, ValueError, OSError))
