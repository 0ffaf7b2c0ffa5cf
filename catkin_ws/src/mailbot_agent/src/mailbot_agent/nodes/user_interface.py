"""ROS node: the paper's user interface (section 5.5): give the robot a mail mission, print its progress.

Interactive: ``rosrun mailbot_agent user_interface`` asks for the sender, receiver and dock posts
(offering the map's post names). Non-interactive: ``--sender post1 --receiver post4 --dock post5
[--wait] [--timeout S]``. A post that is not on the map is refused, with the valid ones, before
anything is sent. The messages go out only once the reasoner is subscribed to ``inbox``.

Exit status: 0 sent (without --wait) or delivered; 1 timeout, or the robot reported the mission failed
(`mailUpdate(failed, REASON)`); 2 bad arguments or post;
3 no reasoner subscribed to inbox within the timeout (default 30 s for that wait).

:ROS Parameters:
    ~map (str, maps/analogue.yaml): the map whose post names are valid (``--map`` overrides it).
:Subscribes:
    outbox (std_msgs/String): the robot's messages, printed as progress lines.
:Publishes:
    inbox (std_msgs/String): ``<m1,user,tell,BROADCAST,dockStation(DOCK)>`` then
        ``<m2,user,achieve,BROADCAST,collectAndDeliverMail(SENDER,RECEIVER)>``.
"""
import argparse
import os
import signal
import sys
import threading
import time
import warnings
from typing import List, Optional

import rospy
from std_msgs.msg import String

from mailbot_agent.progress import (DETAIL, MILESTONE, STEP, MessageError, MissionWatch, describe_message,
                                    format_line, mission_messages, shown, wall_stamp)
from mailbot_perception.maps import MapError, default_map_path, load_map

ROLES = ("sender", "receiver", "dock")


def parse_args(argv: List[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="user_interface", description="Give the mailbot a mission.")
    ap.add_argument("--sender", help="post where the mail is collected")
    ap.add_argument("--receiver", help="post where the mail is delivered")
    ap.add_argument("--dock", help="post of the docking station (default: the map's dock)")
    ap.add_argument("--map", help="map file (default: ~map, else maps/analogue.yaml)")
    ap.add_argument("--wait", action="store_true", help="print progress until delivered (always when interactive)")
    ap.add_argument("--timeout", type=float, default=None, help="give up after S seconds (wall time), exit 1")
    ap.add_argument("--quiet", action="store_true", help="print no progress lines")
    ap.add_argument("--verbose", action="store_true", help="print every plan's message, line following too")
    return ap.parse_args(argv)


def ask(role: str, posts: List[str], default: Optional[str]) -> str:
    hint = f" [{default}]" if default else ""
    while True:
        answer = input(f"{role} post ({', '.join(posts)}){hint}: ").strip() or (default or "")
        if answer in posts:
            return answer
        print(f"'{answer}' is not a post of the map; valid posts: {', '.join(posts)}")


INTERRUPTED = threading.Event()     # set by the first Ctrl-C, so that an interrupt rospy swallowed still counts
STOP_GRACE_S = 3.0                  # for rospy's unregistration from the master after a Ctrl-C


def wall_wait(predicate, timeout: Optional[float], period: float = 0.02) -> bool:
    """Wait in wall time (under /use_sim_time rospy's clock may not run); False on timeout or shutdown."""
    deadline = None if timeout is None else time.monotonic() + timeout
    while not predicate():
        if INTERRUPTED.is_set():
            raise KeyboardInterrupt
        if rospy.is_shutdown() or (deadline is not None and time.monotonic() >= deadline):
            return predicate()
        time.sleep(period)
    return True


class UserInterface:
    def __init__(self, args: argparse.Namespace, level: str) -> None:
        self.args, self.level = args, level
        self.watch: Optional[MissionWatch] = None
        self.done = threading.Event()
        with warnings.catch_warnings():
            # synchronous: both messages are on the wire when publish() returns, even if we exit next
            warnings.simplefilter("ignore")
            self.pub = rospy.Publisher("inbox", String, queue_size=None)
        self.sub = rospy.Subscriber("outbox", String, self.on_outbox, queue_size=None)

    def on_outbox(self, msg: String) -> None:
        try:
            progress = describe_message(msg.data)
        except MessageError as err:
            rospy.logwarn(f"outbox: {err}")
            return
        if self.level and shown(progress, self.level):
            print(format_line(wall_stamp(), progress), flush=True)
        if self.watch is not None:
            self.watch.feed(progress)
            if self.watch.ended:
                self.done.set()

    def send(self, sender: str, receiver: str, dock: str, connect_timeout: float) -> bool:
        if not wall_wait(lambda: self.pub.get_num_connections() > 0, connect_timeout):
            return False
        self.watch = MissionWatch(sender, receiver)
        # the outbox too, so that no progress message of this mission is missed
        wall_wait(lambda: self.sub.get_num_connections() > 0, min(connect_timeout, 5.0))
        if self.level:  # before publishing: the robot's first replies may come back at once
            print(f"[{wall_stamp()}] mission sent: collect at {sender}, deliver to {receiver}, dock at {dock}",
                  flush=True)
        for text in mission_messages(sender, receiver, dock):
            self.pub.publish(String(text))
        return True


def main(argv: Optional[List[str]] = None) -> None:
    signal.signal(signal.SIGINT, _on_sigint)
    try:
        _main(argv)
    except KeyboardInterrupt:   # Ctrl-C at a question or while waiting for the delivery
        print("\nuser_interface: interrupted", file=sys.stderr)
        _leave(130)


def _on_sigint(_signum, _frame) -> None:
    if INTERRUPTED.is_set():    # a second Ctrl-C: no more waiting for anything
        os._exit(130)
    INTERRUPTED.set()
    raise KeyboardInterrupt


def _leave(status: int) -> None:
    """Exit within STOP_GRACE_S: rospy's shutdown, left to its atexit hook, may wait on a lock the
    interrupted main thread held, or on a master that does not answer; nothing is left to flush after it."""
    stopper = threading.Thread(target=rospy.signal_shutdown, args=("interrupted",), daemon=True)
    stopper.start()
    stopper.join(STOP_GRACE_S)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


def _main(argv: Optional[List[str]]) -> None:
    args = parse_args(rospy.myargv(sys.argv)[1:] if argv is None else argv)
    level = "" if args.quiet else (DETAIL if args.verbose else STEP)
    # rospy's own SIGINT handler swallows the KeyboardInterrupt, and input() would go on waiting
    rospy.init_node("user_interface", anonymous=True, disable_signals=True)
    map_path = args.map or rospy.get_param("~map", str(default_map_path()))
    try:
        world = load_map(map_path)
    except MapError as err:
        print(f"user_interface: {err}", file=sys.stderr)
        raise SystemExit(2)
    posts = sorted(world.posts)
    chosen = {"sender": args.sender, "receiver": args.receiver, "dock": args.dock or world.dock}
    for role in ROLES:
        value = chosen[role]
        if value is not None and world.not_a_post(value):
            print(f"user_interface: --{role} {world.not_a_post(value)}", file=sys.stderr)
            raise SystemExit(2)
    interactive = args.sender is None or args.receiver is None or chosen["dock"] is None
    if interactive:
        try:
            for role in ROLES:
                if getattr(args, role) is None:  # the map's dock is offered as the default
                    chosen[role] = ask(role, posts, chosen[role])
        except EOFError:
            print("\nuser_interface: no answer (give --sender, --receiver and --dock to run "
                  "without questions)", file=sys.stderr)
            raise SystemExit(2)
    ui = UserInterface(args, level)
    connect = args.timeout if args.timeout is not None else 30.0
    started = time.monotonic()
    if not ui.send(chosen["sender"], chosen["receiver"], chosen["dock"], connect):
        print(f"user_interface: no reasoner subscribed to {ui.pub.resolved_name} within {connect:g} s",
              file=sys.stderr)
        raise SystemExit(3)
    if not (args.wait or interactive):
        return
    remaining = None if args.timeout is None else max(0.0, args.timeout - (time.monotonic() - started))
    ended = wall_wait(ui.done.is_set, remaining)
    if ui.watch.delivered:
        return
    if ended and ui.watch.failed is not None:
        print(f"user_interface: the robot gave the mission up: {ui.watch.failed}", file=sys.stderr)
        raise SystemExit(1)
    if rospy.is_shutdown():
        raise SystemExit(130)
    print(f"user_interface: timed out after {args.timeout:g} s before the mail was delivered", file=sys.stderr)
    raise SystemExit(1)
