"""`rosrun mailbot_agent mind`: the reasoner's mind (beliefs, events, intentions, actions, mailbox,
last selections), live or from a bag.

    rosrun mailbot_agent mind                      # asks the running reasoner, prints it, exits
    rosrun mailbot_agent mind --json               # the same as one JSON object
    rosrun mailbot_agent mind --watch              # then follows it (each ~mind message), until Ctrl-C
    rosrun mailbot_agent mind --bag run.bag --cycle 220   # rebuilt from a recorded bag (no master)

Live, it publishes on REASONER/mind_request and reads REASONER/mind (mailbot_agent.mind says what
those messages hold). From a bag it reads the REASONER/mind messages and rebuilds the mind of the
last one at or before the cycle (the bag has one every 1/~mind_rate s, plus keyframes).
"""
from __future__ import annotations

import argparse
import json
import sys
import threading
import time
from typing import List, Optional

from jasonpy.mind import render_text
from mailbot_agent.mind import MindMessageError, MindTrack, mind_at_cycle


def _show(mind: dict, as_json: bool) -> str:
    return json.dumps(mind, separators=(",", ":")) + "\n" if as_json else render_text(mind)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="mind", description=__doc__.split("\n")[0])
    ap.add_argument("--reasoner", default="/reasoner", help="the reasoner node's name (default /reasoner)")
    ap.add_argument("--json", action="store_true", help="JSON instead of text (one object per line)")
    ap.add_argument("--watch", action="store_true", help="keep printing the mind as it changes")
    ap.add_argument("--bag", help="read the mind from this bag instead of the running reasoner")
    ap.add_argument("--cycle", type=int, help="with --bag: the mind at this cycle (default: the last)")
    ap.add_argument("--timeout", type=float, default=10.0, help="s to wait for the reasoner's answer")
    return ap


def from_bag(path: str, topic: str, cycle: Optional[int], as_json: bool) -> int:
    import rosbag
    try:
        bag = rosbag.Bag(path)
    except (OSError, rosbag.ROSBagException) as err:
        print(f"mind: {path}: cannot read bag: {err}", file=sys.stderr)
        return 2
    with bag:
        topics = bag.get_type_and_topic_info().topics
        if topic not in topics:
            minds = [t for t in topics if t.endswith("/mind")]
            print(f"mind: {path} has no {topic} messages" + (f" (it has {', '.join(minds)}: --reasoner)" if minds
                                                               else " (record the reasoner's ~mind topic)"),
                  file=sys.stderr)
            return 1
        try:
            mind, n = mind_at_cycle((m.data for _, m, _ in bag.read_messages(topics=[topic])), cycle)
        except MindMessageError as err:
            print(f"mind: {path}: {err}", file=sys.stderr)
            return 1
    if mind is None:
        where = f" at or before cycle {cycle}" if cycle is not None else ""
        print(f"mind: {path}: no whole mind{where} ({n} {topic} messages read, no keyframe among them)",
              file=sys.stderr)
        return 1
    if cycle is not None and mind["cycle"] != cycle:
        print(f"mind: cycle {cycle} was not published; this is cycle {mind['cycle']}, the last before it "
              f"(~mind_rate sets how often the reasoner publishes)", file=sys.stderr)
    sys.stdout.write(_show(mind, as_json))
    return 0


class Live:
    """Asks the reasoner for its whole mind, then (watching) follows its ~mind messages."""

    def __init__(self, reasoner: str, as_json: bool, watch: bool, timeout: float) -> None:
        import rospy
        from std_msgs.msg import String
        self.rospy, self.String = rospy, String
        self.as_json, self.watch, self.timeout = as_json, watch, timeout
        self.track = MindTrack()
        self.answered = threading.Event()
        self.tag = f"{rospy.get_name()}-{time.monotonic_ns()}"
        self.topic = reasoner.rstrip("/") + "/mind"
        self.lock = threading.Lock()
        self.pub = rospy.Publisher(reasoner.rstrip("/") + "/mind_request", String, queue_size=1, latch=False)
        self.sub = rospy.Subscriber(self.topic, String, self._on_mind, queue_size=100)

    def _on_mind(self, msg) -> None:
        with self.lock:
            try:
                parsed = self.track.parse(msg.data)
            except MindMessageError as err:
                self.rospy.logwarn(f"mind: {err}")
                return
            mine = parsed.get("request") == self.tag
            if not self.answered.is_set() and not mine:
                return            # before our keyframe, diffs have nothing to apply to
            if not self.track.take(parsed):
                return
            if mine or self.watch:
                sys.stdout.write(_show(self.track.mind, self.as_json) + ("" if self.as_json else "\n"))
                sys.stdout.flush()
            self.answered.set()

    def run(self) -> int:
        rospy = self.rospy
        deadline = time.monotonic() + self.timeout
        while not rospy.is_shutdown() and time.monotonic() < deadline and not self.answered.is_set():
            if self.pub.get_num_connections() > 0 and self.sub.get_num_connections() > 0:
                self.pub.publish(self.String(self.tag))
            self.answered.wait(0.5 if self.pub.get_num_connections() else 0.1)
        if not self.answered.is_set():
            if not rospy.is_shutdown():
                rospy.logerr(f"mind: no answer on {self.topic} within {self.timeout:g} s: is the reasoner "
                             f"running (roslaunch launch/sim.launch)? --reasoner names another one")
                return 1
            return 0
        while self.watch and not rospy.is_shutdown():
            time.sleep(0.1)
        return 0


def main(argv: Optional[List[str]] = None) -> None:
    import rospy
    argv = rospy.myargv(sys.argv if argv is None else argv)[1:]
    a = _parser().parse_args(argv)
    if a.cycle is not None and not a.bag:
        _parser().error("--cycle needs --bag (a live mind is the current one)")
    if a.bag:
        sys.exit(from_bag(a.bag, a.reasoner.rstrip("/") + "/mind", a.cycle, a.json))
    # not the node shell: its INFO lines would go to stdout, into the --json output; rospy's own
    # SIGINT handling ends the waits below within 0.1 s
    rospy.init_node("mind_inspector", anonymous=True, log_level=rospy.WARN)
    code = Live(a.reasoner, a.json, a.watch, a.timeout).run()
    rospy.signal_shutdown("done")
    sys.exit(code)
