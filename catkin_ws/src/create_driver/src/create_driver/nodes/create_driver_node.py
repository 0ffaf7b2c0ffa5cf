"""ROS node: the iRobot Create 2 over its Open Interface, with create_autonomy's topic surface.

:ROS Parameters:
    ~dev (str, /dev/ttyUSB0): serial device (a virtual Create 2's `port` works too)
    ~baud (int, 115200)
    ~base_frame (str, base_footprint), ~odom_frame (str, odom)
    ~latch_cmd_duration (float, 0.2): s without cmd_vel before the wheels stop
    ~loop_hz (float, 10): publishing rate of odom, tf, battery, bumper, mode
    ~publish_tf (bool, true): broadcast odom -> base_footprint
    ~stream_timeout (float, 1.0): s without a stream frame before it is re-requested
    ~reconnect_max_backoff (float, 5.0): s, longest wait between attempts to reopen the port
    ~diagnostics_hz (float, 1.0)
    ~undock_distance (float, 0.25 m), ~undock_speed (float, 0.1 m/s),
    ~undock_turn (float, pi/2 rad: set it so the robot faces the tape), ~undock_turn_speed (float, 1.0 rad/s)
    ~light_bumper_stop_mask (int, 63): light bumper bits (1 left .. 32 right) that stop forward motion
    ~brc_gpio (str, ""): sysfs value file of the GPIO wired to the Create's BRC pin, e.g.
        /sys/class/gpio/gpio23/value (exported, direction out); "" = not wired
    ~brc_keepalive (float, 60.0): s between the BRC pulses that keep the robot awake

:Subscribes:
    cmd_vel (geometry_msgs/Twist), dock (std_msgs/Empty), undock (std_msgs/Empty),
    as create_autonomy: power_led (std_msgs/UInt8MultiArray: [colour 0 green..255 red] or
    [colour, intensity]), debris_led, spot_led, dock_led, check_led (std_msgs/Bool),
    set_ascii (std_msgs/UInt8MultiArray: up to 4 character codes 32..126),
    define_song (create_driver/DefineSong), play_song (create_driver/PlaySong). The driver itself
    lights the check LED while its safety stop holds (and puts it out when all has cleared).

:Publishes:
    odom (nav_msgs/Odometry), tf odom -> base_footprint,
    battery/charge_ratio, battery/charge (Ah), battery/capacity (Ah), battery/voltage (V),
    battery/current (A) (std_msgs/Float32), battery/temperature (std_msgs/Int16, degC),
    battery/charging_state (create_driver/ChargingState), bumper (create_driver/Bumper),
    cliff (create_driver/Cliff), wheeldrop (std_msgs/Empty, each update while a wheel is dropped),
    mode (create_driver/Mode), undock_result (std_msgs/String: "done" once backed off and turned,
    "failed: why" otherwise), diagnostics (diagnostic_msgs/DiagnosticArray: link, safety, battery)

Battery topics are published only from believable readings (create_driver.battery_sanity): until
the first one they are silent, after an impossible one the last good value is published again.
"""
from __future__ import annotations

import math
import os
import threading
import time

import rospy
import serial
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Quaternion, TransformStamped, Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, Empty, Float32, Int16, String, UInt8MultiArray

from create_driver.driver import CreateDriver, DriverConfig, DriverStatus, Update
from create_driver.msg import Bumper, ChargingState, Cliff, DefineSong, Mode, PlaySong
from create_driver.oi import LIGHT_BUMPER_BITS, OIError
from mailbot_common.node_main import run_node, until_stopped

POSE_COVARIANCE = [0.0] * 36
TWIST_COVARIANCE = [0.0] * 36
for _i, _v in zip((0, 7, 14, 21, 28, 35), (1e-3, 1e-3, 1e6, 1e6, 1e6, 5e-3)):
    POSE_COVARIANCE[_i] = _v
    TWIST_COVARIANCE[_i] = _v


def yaw_quaternion(theta: float) -> Quaternion:
    return Quaternion(0.0, 0.0, math.sin(theta / 2.0), math.cos(theta / 2.0))


class CreateDriverNode:
    def __init__(self) -> None:
        self.dev = rospy.get_param("~dev", "/dev/ttyUSB0")
        self.baud = int(rospy.get_param("~baud", 115200))
        self.base_frame = rospy.get_param("~base_frame", "base_footprint")
        self.odom_frame = rospy.get_param("~odom_frame", "odom")
        self.loop_hz = float(rospy.get_param("~loop_hz", 10.0))
        self.publish_tf = bool(rospy.get_param("~publish_tf", True))
        self.diagnostics_period = 1.0 / float(rospy.get_param("~diagnostics_hz", 1.0))
        mask = rospy.get_param("~light_bumper_stop_mask", 0x3F)
        if isinstance(mask, bool) or not isinstance(mask, int) or not 0 <= mask <= 0x3F:
            raise ValueError(f"~light_bumper_stop_mask must be an integer 0..63 (bits 1 left .. 32 right), "
                             f"not {mask!r}")
        brc_gpio = str(rospy.get_param("~brc_gpio", ""))
        if brc_gpio and not os.path.isfile(brc_gpio):
            raise ValueError(f"~brc_gpio: {brc_gpio} is not a file; export the pin first "
                             f"(echo N > /sys/class/gpio/export; echo out > /sys/class/gpio/gpioN/direction)")
        config = DriverConfig(
            latch_cmd_duration=float(rospy.get_param("~latch_cmd_duration", 0.2)),
            stream_timeout=float(rospy.get_param("~stream_timeout", 1.0)),
            reconnect_max=float(rospy.get_param("~reconnect_max_backoff", 5.0)),
            undock_backoff_m=float(rospy.get_param("~undock_distance", 0.25)),
            undock_speed=float(rospy.get_param("~undock_speed", 0.1)),
            undock_turn_rad=float(rospy.get_param("~undock_turn", math.pi / 2)),
            undock_turn_speed=float(rospy.get_param("~undock_turn_speed", 1.0)),
            light_bumper_stop_mask=mask,
            brc_gpio=brc_gpio,
            brc_keepalive=float(rospy.get_param("~brc_keepalive", 60.0)))
        # under a simulator's /clock the latch and stream timeouts are in simulated seconds, like the robot
        clock = rospy.get_time if rospy.get_param("/use_sim_time", False) else time.monotonic
        self.driver = CreateDriver(self._open_port, config, clock=clock,
                                   log=lambda m: rospy.loginfo("create_driver: %s", m))
        self._published: Update | None = None
        self._last_diag = 0.0

        self.pub_odom = rospy.Publisher("odom", Odometry, queue_size=10)
        self.pub_ratio = rospy.Publisher("battery/charge_ratio", Float32, queue_size=5)
        self.pub_charge = rospy.Publisher("battery/charge", Float32, queue_size=5)
        self.pub_capacity = rospy.Publisher("battery/capacity", Float32, queue_size=5)
        self.pub_voltage = rospy.Publisher("battery/voltage", Float32, queue_size=5)
        self.pub_current = rospy.Publisher("battery/current", Float32, queue_size=5)
        self.pub_temperature = rospy.Publisher("battery/temperature", Int16, queue_size=5)
        self.pub_charging = rospy.Publisher("battery/charging_state", ChargingState, queue_size=5)
        self.pub_bumper = rospy.Publisher("bumper", Bumper, queue_size=5)
        self.pub_mode = rospy.Publisher("mode", Mode, queue_size=5)
        self.pub_cliff = rospy.Publisher("cliff", Cliff, queue_size=5)
        self.pub_wheeldrop = rospy.Publisher("wheeldrop", Empty, queue_size=5)
        self.pub_undock_result = rospy.Publisher("undock_result", String, queue_size=5, latch=True)
        self.pub_diag = rospy.Publisher("diagnostics", DiagnosticArray, queue_size=5)
        self.tf = tf2_ros.TransformBroadcaster() if self.publish_tf else None
        rospy.Subscriber("cmd_vel", Twist, self._on_cmd_vel, queue_size=1)
        rospy.Subscriber("dock", Empty, lambda _: self._on_station("dock"), queue_size=1)
        rospy.Subscriber("undock", Empty, lambda _: self._on_station("undock"), queue_size=1)
        rospy.Subscriber("power_led", UInt8MultiArray, self._on_power_led, queue_size=10)
        for led in ("debris", "spot", "dock", "check"):
            rospy.Subscriber(led + "_led", Bool, self._on_led, callback_args=led, queue_size=10)
        rospy.Subscriber("set_ascii", UInt8MultiArray, self._on_ascii, queue_size=10)
        rospy.Subscriber("define_song", DefineSong, self._on_define_song, queue_size=10)
        rospy.Subscriber("play_song", PlaySong, self._on_play_song, queue_size=10)
        rospy.on_shutdown(self.driver.close)   # the wheels stop as soon as the node is asked to

    def _open_port(self) -> serial.Serial:
        return serial.Serial(self.dev, self.baud, timeout=0.02)

    # ------------------------------------------------------------ inputs

    def _on_cmd_vel(self, msg: Twist) -> None:
        if not (math.isfinite(msg.linear.x) and math.isfinite(msg.angular.z)):
            rospy.logwarn("create_driver: ignoring non-finite cmd_vel %s, %s", msg.linear.x, msg.angular.z)
            return
        self.driver.set_velocity(msg.linear.x, msg.angular.z)

    def _on_station(self, what: str) -> None:
        rospy.loginfo("create_driver: %s", what)
        self.driver.dock() if what == "dock" else self.driver.undock()

    def _on_power_led(self, msg: UInt8MultiArray) -> None:
        data = list(bytearray(msg.data))
        if len(data) not in (1, 2):
            rospy.logerr("create_driver: power_led takes [colour] or [colour, intensity], not %s", data)
            return
        self.driver.set_leds(power_color=data[0], power_intensity=data[1] if len(data) == 2 else 255)

    def _on_led(self, msg: Bool, led: str) -> None:
        self.driver.set_leds(**{led: bool(msg.data)})

    def _on_ascii(self, msg: UInt8MultiArray) -> None:
        data = list(bytearray(msg.data))
        try:
            if not 1 <= len(data) <= 4:
                raise OIError(f"1 to 4 character codes, not {len(data)}")
            self.driver.set_ascii("".join(chr(c) for c in data))
        except OIError as e:
            rospy.logerr("create_driver: set_ascii %s refused: %s", data, e)

    def _on_define_song(self, msg: DefineSong) -> None:
        notes = list(bytearray(msg.notes))
        try:
            if msg.length != len(notes):
                raise OIError(f"length {msg.length} but {len(notes)} notes")
            self.driver.define_song(msg.song, notes, list(msg.durations))
        except OIError as e:
            rospy.logerr("create_driver: define_song %d refused: %s", msg.song, e)

    def _on_play_song(self, msg: PlaySong) -> None:
        try:
            self.driver.play_song(msg.song)
        except OIError as e:
            rospy.logerr("create_driver: play_song refused: %s", e)

    # ------------------------------------------------------------ outputs

    def _publish(self, update: Update) -> None:
        now = rospy.Time.now()
        s, o = update.state, update.odom
        odom = Odometry()
        odom.header.stamp = now
        odom.header.frame_id = self.odom_frame
        odom.child_frame_id = self.base_frame
        odom.pose.pose.position.x = o.pose.x
        odom.pose.pose.position.y = o.pose.y
        odom.pose.pose.orientation = yaw_quaternion(o.pose.theta)
        odom.pose.covariance = POSE_COVARIANCE
        odom.twist.twist.linear.x = o.linear
        odom.twist.twist.angular.z = o.angular
        odom.twist.covariance = TWIST_COVARIANCE
        self.pub_odom.publish(odom)
        if self.tf is not None:
            t = TransformStamped()
            t.header = odom.header
            t.child_frame_id = self.base_frame
            t.transform.translation.x = o.pose.x
            t.transform.translation.y = o.pose.y
            t.transform.rotation = odom.pose.pose.orientation
            self.tf.sendTransform(t)
        if update.battery_valid:
            self.pub_ratio.publish(Float32(s.charge_ratio))
            self.pub_charge.publish(Float32(s.charge))
            self.pub_capacity.publish(Float32(s.capacity))
        self.pub_voltage.publish(Float32(s.voltage))
        self.pub_current.publish(Float32(s.current))
        self.pub_temperature.publish(Int16(s.temperature))
        charging = ChargingState(state=int(s.charging_state))
        charging.header.stamp = now
        self.pub_charging.publish(charging)
        bumper = Bumper(is_left_pressed=s.bump_left, is_right_pressed=s.bump_right)
        bumper.header.stamp = now
        bumper.header.frame_id = self.base_frame
        for bit, name in enumerate(LIGHT_BUMPER_BITS):
            setattr(bumper, "is_light_" + name, bool(s.light_bumper & (1 << bit)))
            setattr(bumper, "light_signal_" + name, s.light_signals[bit])
        self.pub_bumper.publish(bumper)
        if s.lifted:   # before the cliffs: a lifted robot's cliffs are the lift's, not an edge's
            self.pub_wheeldrop.publish(Empty())
        self.pub_cliff.publish(Cliff(*([bumper.header] + list(s.cliffs))))
        mode = Mode(mode=int(s.mode))
        mode.header.stamp = now
        self.pub_mode.publish(mode)

    def _publish_diagnostics(self, status: DriverStatus) -> None:
        d = DiagnosticStatus(name="create_driver: Create 2 serial link", hardware_id=self.dev)
        if not status.connected:
            d.level, d.message = DiagnosticStatus.ERROR, "disconnected"
        elif status.seconds_since_frame is None or status.seconds_since_frame > 0.5:
            d.level, d.message = DiagnosticStatus.WARN, "connected, no stream"
        else:
            d.level, d.message = DiagnosticStatus.OK, "streaming"
        since = "" if status.seconds_since_frame is None else f"{status.seconds_since_frame:.3f}"
        for key, value in (("connected", status.connected), ("frames received", status.frames_received),
                           ("frames dropped", status.frames_dropped),
                           ("checksum errors", status.checksum_errors),
                           ("malformed frames", status.malformed_frames),
                           ("dropped bytes", status.dropped_bytes),
                           ("stream re-requests", status.stream_rerequests),
                           ("OI re-inits", status.oi_reinits), ("port reopens", status.port_reopens),
                           ("BRC pulses", status.brc_pulses),
                           ("undocks completed", status.undocks_completed),
                           ("undocks timed out", status.undocks_timed_out),
                           ("connects", status.connects), ("disconnects", status.disconnects),
                           ("seconds since frame", since), ("undocking", status.undocking),
                           ("last error", status.last_error)):
            d.values.append(KeyValue(key=key, value=str(value)))
        safety = DiagnosticStatus(name="create_driver: safety stop", hardware_id=self.dev)
        if status.hazards == "none":
            safety.level, safety.message = DiagnosticStatus.OK, "clear"
        else:
            safety.level, safety.message = DiagnosticStatus.WARN, "forward motion stopped: " + status.hazards
        safety.values = [KeyValue(key="active", value=status.hazards)] + [
            KeyValue(key=key, value=str(value)) for key, value in status.safety_counters]
        battery = DiagnosticStatus(name="create_driver: battery readings", hardware_id=self.dev,
                                   level=DiagnosticStatus.OK, message="ok")
        if status.battery_dropped:
            battery.message = f"{status.battery_dropped} impossible readings dropped"
        battery.values = [KeyValue(key="readings dropped", value=str(status.battery_dropped)),
                          KeyValue(key="last dropped", value=status.battery_last_reason)]
        msg = DiagnosticArray(status=[d, safety, battery])
        msg.header.stamp = rospy.Time.now()
        self.pub_diag.publish(msg)

    # ------------------------------------------------------------ loops

    def _read_loop(self) -> None:
        while not rospy.is_shutdown():
            try:
                self.driver.poll()
            except Exception as e:  # noqa: BLE001 - the node must go on; the core counts faults itself
                rospy.logerr("create_driver: unexpected error in the read loop: %s", e)
                time.sleep(0.1)
            if not self.driver.connected:
                time.sleep(0.02)

    def _publish_latest(self) -> None:
        for event in self.driver.pop_events():
            rospy.loginfo("create_driver: %s: %s", event.kind, event.text)
            self.pub_undock_result.publish(String("done" if event.kind == "undocked" else "failed: " + event.text))
        latest = self.driver.latest
        if latest is not None and latest is not self._published and self.driver.connected:
            self._published = latest
            self._publish(latest)
        wall = time.monotonic()
        if wall - self._last_diag >= self.diagnostics_period:
            self._last_diag = wall
            self._publish_diagnostics(self.driver.status())

    def spin(self) -> None:
        reader = threading.Thread(target=self._read_loop, name="create_serial", daemon=True)
        reader.start()
        rate = rospy.Rate(self.loop_hz)
        until_stopped(self._publish_latest, rate)
        self.driver.close()
        reader.join(1.0)


def main() -> None:
    run_node("create_driver", CreateDriverNode, CreateDriverNode.spin)


if __name__ == "__main__":
    main()
