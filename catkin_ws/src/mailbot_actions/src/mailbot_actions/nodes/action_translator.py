"""ROS node: agent actions -> cmd_vel, dock, undock and setDestination (paper section 5.6).

Its clock is ROS time (simulated under /use_sim_time), as the lockstep trial runner's, so drive and
turn durations are simulated seconds on the simulator. The line state for turn-until-centred is taken from ``line(X)`` on ``perceptions`` (so it works with
either line sensor backend), not from the simulator's raw topic.

:ROS Parameters:
    ~rate (float, 20.0): Hz at which the active motion is repeated on cmd_vel.
    ~forward_speed (float, 0.2): drive(forward), m/s.
    ~correct_linear, ~correct_angular (float, 0.15, 0.35): drive(left|right), m/s and rad/s.
    ~turn_angular (float, 0.6): turn(left|right|around) in place, rad/s.
    ~spiral_linear, ~spiral_angular, ~spiral_pitch (float, 0.1, 1.0, 0.08): drive(spiral): an
        Archimedean spiral from radius spiral_linear/spiral_angular, loops spiral_pitch m apart, widening
        with the time searched, toward the side the line was last seen.
    ~drive_time (float, 0.5): s one drive action lasts before the robot is stopped.
    ~turn_timeout (float, 8.0): s before a turn that never finds the line centred gives up.
    ~turn_exit_time (float, 0.75): s driven on along the found line after a turn, to leave the post.
    ~turn_min_angle (float, 0.6): rad a turn turns before a centred line counts as the one it sought.
    ~turn_around_min_angle (float, 2.6): the same for turn(around), the U-turn (past branches on its left).
    ~post_lead (float, 0.05): m short of a post's centre where the camera first reads its code (its
        mount): a turn or stop told as the code comes into view drives on that far first.
    ~post_clear_time (float, 0.35): s a turn drives on after the post left view (the agent's view lags).
    ~undock_backoff_time (float, 2.5): s the Create backs off its dock after station(undock)
        (create_driver's ~undock_distance / ~undock_speed, facing the dock: ~undock_turn 0); a turn told
        meanwhile turns on the post after it. 0 where the driver turns the robot round itself (robot.launch).
    ~search_found_time (float, 0.3): s the line must stay in view to end a spiral search (a blip of a
        flickering diode goes on with the same spiral instead of starting a new one where the robot is).
    ~recover_linear, ~recover_angular, ~recover_time (float, 0.1, 1.0, 0.6): a line lost within
        recover_time s of being seen off to one side (a bend sharper than drive(left|right) follows) is
        looked for on that side first: drive(forward) curves that way (m/s, rad/s) meanwhile, not with a
        post's code in view (a corner: its centre is straight on).
    ~recover_min_off (float, 0.15): s the line must have been off to that side before it was lost (at a
        corner the side diode sees the tape across for one 0.1 s sample; the curve cut the corner).
    ~realign_tolerance (float, 0.05): rad off the tape's heading (where it last drove along the line)
        that station(dock) turns back first, so that the Create docks and backs off along the tape.
    ~action_feedback (bool, false): take the actions from action_requests and answer each on
        action_status (the reasoner's ~action_feedback), instead of reading actions.
    ~station_timeout (float, 30.0): s before a station(dock|undock) request fails when the Create
        does not report charging (or no longer charging).
:Subscribes:
    actions (std_msgs/String): one literal, e.g. ``drive(forward)``, ``turn(left)``, ``station(dock)``,
        ``setDestination(post4)``; not read with ~action_feedback.
    action_requests (mailbot_agent/Action), battery/charging_state (create_driver/ChargingState):
        with ~action_feedback.
    perceptions (std_msgs/String): ``line(X)`` is picked out of each message.
:Publishes:
    cmd_vel (geometry_msgs/Twist), dock (std_msgs/Empty), undock (std_msgs/Empty),
    setDestination (std_msgs/String): the post name.
    action_status (mailbot_agent/ActionStatus): with ~action_feedback, one answer per request
        (see mailbot_actions.translation for when each action succeeds or fails).
"""
import threading

import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import Empty, String

from jasonpy.wire import WireError
from mailbot_common.node_main import run_node
from mailbot_actions.translation import Dock, SetDestination, Speeds, Translator, Undock, Velocity

def charging_states(ChargingState) -> frozenset:  # noqa: N803 (the message class)
    """The Open Interface states in which the Create is on its charger and charging."""
    return frozenset((ChargingState.CHARGE_RECONDITION, ChargingState.CHARGE_FULL, ChargingState.CHARGE_TRICKLE))


_LOG = {"debug": rospy.logdebug, "info": rospy.loginfo, "warn": rospy.logwarn, "error": rospy.logerr}


def speeds_from_params() -> Speeds:
    d = Speeds()
    p = lambda name, default: float(rospy.get_param("~" + name, default))  # noqa: E731
    return Speeds(forward=p("forward_speed", d.forward), correct_linear=p("correct_linear", d.correct_linear),
                  correct_angular=p("correct_angular", d.correct_angular), turn_angular=p("turn_angular", d.turn_angular),
                  spiral_linear=p("spiral_linear", d.spiral_linear), spiral_angular=p("spiral_angular", d.spiral_angular),
                  spiral_pitch=p("spiral_pitch", d.spiral_pitch), drive_time=p("drive_time", d.drive_time),
                  turn_timeout=p("turn_timeout", d.turn_timeout),
                  turn_exit_time=p("turn_exit_time", d.turn_exit_time),
                  turn_min_angle=p("turn_min_angle", d.turn_min_angle),
                  turn_around_min_angle=p("turn_around_min_angle", d.turn_around_min_angle),
                  post_lead=p("post_lead", d.post_lead), post_clear_time=p("post_clear_time", d.post_clear_time),
                  search_found_time=p("search_found_time", d.search_found_time),
                  recover_linear=p("recover_linear", d.recover_linear),
                  recover_angular=p("recover_angular", d.recover_angular),
                  recover_time=p("recover_time", d.recover_time),
                  recover_min_off=p("recover_min_off", d.recover_min_off),
                  realign_tolerance=p("realign_tolerance", d.realign_tolerance),
                  station_timeout=p("station_timeout", d.station_timeout),
                  undock_backoff_time=p("undock_backoff_time", d.undock_backoff_time))


class ActionTranslatorNode:
    def __init__(self) -> None:
        self.translator = Translator(speeds_from_params(), log=lambda level, msg: _LOG[level](msg))
        self.lock = threading.Lock()
        self.cmd_vel = rospy.Publisher("cmd_vel", Twist, queue_size=10)
        self.dock = rospy.Publisher("dock", Empty, queue_size=1)
        self.undock = rospy.Publisher("undock", Empty, queue_size=1)
        self.destination = rospy.Publisher("setDestination", String, queue_size=10)
        rospy.Subscriber("perceptions", String, self.on_perceptions, queue_size=20)
        self.status = None
        if bool(rospy.get_param("~action_feedback", False)):
            self._subscribe_requests()
        else:
            rospy.Subscriber("actions", String, self.on_action, queue_size=20)
        self.timer = rospy.Timer(rospy.Duration(1.0 / float(rospy.get_param("~rate", 20.0))), self.on_tick)

    def _subscribe_requests(self) -> None:
        from create_driver.msg import ChargingState
        from mailbot_agent.msg import Action, ActionStatus
        self.ActionStatus, self.charging_states = ActionStatus, charging_states(ChargingState)
        self.status = rospy.Publisher("action_status", ActionStatus, queue_size=100)
        rospy.Subscriber("action_requests", Action, self.on_request, queue_size=100)
        rospy.Subscriber("battery/charging_state", ChargingState, self.on_charging, queue_size=5)

    def on_action(self, msg: String) -> None:
        with self.lock:
            self.send(self.translator.on_action(msg.data, rospy.get_time()))

    def on_request(self, msg) -> None:
        with self.lock:
            self.send(self.translator.on_action(msg.action, rospy.get_time(), request=msg.id))

    def on_charging(self, msg) -> None:
        with self.lock:
            self.send(self.translator.on_charging(msg.state in self.charging_states, rospy.get_time()))

    def on_perceptions(self, msg: String) -> None:
        with self.lock:
            try:
                commands = self.translator.on_perceptions(msg.data, rospy.get_time())
            except WireError as exc:
                rospy.logwarn_throttle(10.0, f"perceptions: {exc}; message ignored")
                return
            self.send(commands)

    def on_tick(self, _event) -> None:
        with self.lock:
            self.send(self.translator.tick(rospy.get_time()))

    def send(self, commands) -> None:
        self._commands(commands)
        if self.status is not None:
            for a in self.translator.take_answers():
                code = (self.ActionStatus.SUCCEEDED if a.ok else
                        self.ActionStatus.TIMED_OUT if a.timed_out else self.ActionStatus.FAILED)
                self.status.publish(self.ActionStatus(id=a.request, status=code, reason=a.reason))

    def _commands(self, commands) -> None:
        for c in commands:
            if isinstance(c, Velocity):
                t = Twist()
                t.linear.x, t.angular.z = c.linear, c.angular
                self.cmd_vel.publish(t)
            elif isinstance(c, Dock):
                self.dock.publish(Empty())
            elif isinstance(c, Undock):
                self.undock.publish(Empty())
            elif isinstance(c, SetDestination):
                self.destination.publish(String(c.post))


def main() -> None:
    run_node("action_translator", ActionTranslatorNode)
