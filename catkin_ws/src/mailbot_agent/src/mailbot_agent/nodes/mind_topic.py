"""The reasoner node's ~mind and ~mind_request (mailbot_agent.mind has the logic; reasoner.py documents them).

The reasoning thread only says when a message is due; a thread of this module's own captures the
mind between two cycles, encodes and publishes it (and answers requests), so capturing, rendering,
diffing and JSON never lengthen a cycle.
"""
import queue
import threading
import warnings

import rospy
from std_msgs.msg import String

from mailbot_agent.mind import MindPublisher


class MindTopic:
    def __init__(self, agent, rate_hz: float, keyframe_every: int) -> None:
        self.core = MindPublisher(agent, rate_hz, keyframe_every)
        self._queue: "queue.Queue" = queue.Queue(maxsize=8)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.pub = rospy.Publisher("~mind", String, queue_size=20)
        self.sub = rospy.Subscriber("~mind_request", String, self._on_request, queue_size=5)
        self._thread = threading.Thread(target=self._publish_loop, name="mind", daemon=True)
        self._thread.start()

    def after_cycle(self) -> None:
        if self.core.after_cycle():
            try:
                self._queue.put_nowait(None)
            except queue.Full:   # the publisher lags behind: this one is skipped, the next diff covers it
                rospy.logdebug("mind: message skipped (publisher busy)")

    def _on_request(self, msg: String) -> None:
        try:
            self._queue.put(msg.data or "request", timeout=1.0)
        except queue.Full:
            rospy.logwarn("mind: request dropped (publisher busy)")

    def _publish_loop(self) -> None:
        while not rospy.is_shutdown():
            try:
                request = self._queue.get(timeout=0.5)
            except queue.Empty:
                continue
            text = self.core.encode(self.core.capture_now(), request=request)
            try:
                self.pub.publish(String(text))
            except rospy.ROSException:   # shutting down
                return
