"""ROS node: the paper's SAVI ROS BDI layer, running an AgentSpeak program on the ROS graph.

:ROS Parameters:
    ~asl (str, required): the agent program (.asl). One that does not load stops the node with
        ``file:line:col: message`` and exit status 1, before it subscribes to anything.
    ~agent_name (str, "0"): the agent's name; inbox messages for it or for BROADCAST are taken.
    ~trusted_senders (list of str, [user]): senders whose messages reach the agent; others are
        dropped with a warning naming the sender.
    ~accept_plans (bool, false): accept tellHow/untellHow/askHow from trusted senders.
    ~cycle_in_callback (bool, true): a perception's subscriber thread runs the cycle it makes due
        itself, when no cycle is running (one thread wake-up less between perception and action);
        false: every cycle runs in the node's main thread. Traces are the same either way.
    ~keep_up (bool, true): while external events or accepted inbox messages are still queued after
        a cycle, the next cycle runs at once, without waiting for a perception and with no belief
        update (Jason's loop); false is SAVI's, where they wait for the next perception.
    ~cycle_while_busy (bool, false): false is SAVI (a cycle only when perceptions arrive); true
        also cycles, with no belief update, while the agent has events or intentions pending, as
        Jason's own loop does (with mailbot.asl, whose goals recurse, that is continuous cycling).
    ~action_feedback (bool, false): false is SAVI's (an action succeeds when published); true
        also sends each action with a fresh id on action_requests and suspends its intention until
        a status with that id comes on action_status, or ~action_timeout passes; a failure or a
        timeout fails the action as Jason does (mailbot_agent.feedback).
    ~action_timeout (float, 30.0): s, in ROS time, before an unanswered action fails.
    ~publish_cycles (bool, false): publish what each cycle perceived on ~cycles (debugging, tests).
    ~perception_mode (str, "savi"): "savi": a cycle perceives the messages that arrived since the
        previous one (the paper's semantics); "latched": it perceives the newest message of every
        publisher younger than ~latch_max_age (see mailbot_agent.savi.LatchedPerceptions).
    ~latch_max_age (float, 0.25): s, in ROS time (simulated under /use_sim_time).
    ~mind_rate (float, 2.0): Hz, wall time: how often at most the agent's mind is published on
        ~mind, after a cycle; 0: only when asked on ~mind_request.
    ~mind_keyframe (int, 20): every how many ~mind messages the whole mind is sent (diffs between).
:Subscribes:
    perceptions (std_msgs/String): ground literals separated by whitespace (jasonpy.wire; a message
        that is not is refused whole, with a warning); every message that arrived since the
        previous cycle is that cycle's percepts (SAVI's semantics). The loop waits while none has.
    inbox (std_msgs/String): Jason messages ``<mid,sender,ilf,receiver,content>``.
    ~mind_request (std_msgs/String): any text: the whole mind is published on ~mind at once (also
        while no cycle runs), with that text as its ``request``.
:Subscribes (with ~action_feedback):
    action_status (mailbot_agent/ActionStatus): the outcome of the request with that id.
:Publishes:
    actions (std_msgs/String): each action when the agent executes it (reported successful at once,
        unless ~action_feedback).
    action_requests (mailbot_agent/Action): with ~action_feedback, each action and its id.
    outbox (std_msgs/String): ``.send``/``.broadcast`` messages, e.g. ``<mid1,0,tell,BROADCAST,...>``.
    reasoningPerformance (std_msgs/String): one JSON object per cycle, e.g.
        ``{"ms": 0.084, "perceptions": 1, "oldest_age_ms": 3.0}``: ``ms`` the cycle's length (wall
        time, also under /use_sim_time: it is the reasoning's own cost); ``perceptions`` the
        perception messages that arrived since the previous cycle; ``oldest_age_ms`` how long the
        first of them had waited when the cycle took them, in ROS time (simulated under
        /use_sim_time, as the bag's stamps), null when none arrived. Bags recorded before these
        fields carry the bare length (``0.084``), which is also JSON.
    ~cycles (std_msgs/String): with ~publish_cycles, one JSON object per cycle
        (cycle, messages, arrived, oldest_age_ms, percepts, mail, actions, sent, ms).
    ~mind (std_msgs/String): the agent's mind (JSON: beliefs, events, intentions, pending actions,
        mailbox, last selections), keyframes and diffs (mailbot_agent.mind; ``rosrun mailbot_agent mind``).
"""
import gc
import json
import time
import warnings

import rospy
from std_msgs.msg import String

from jasonpy import AslSyntaxError
from mailbot_common.node_main import run_node
from mailbot_agent.nodes.mind_topic import MindTopic
from mailbot_agent.feedback import build_feedback_agent
from mailbot_agent.savi import (CycleReport, LatchedPerceptions, PerceptionQueue, SaviLoop, build_agent,
                                performance_message, rounded_ms)


def _publisher(topic: str, kind=String) -> rospy.Publisher:
    # Synchronous publishers: publish() returns once the message is written to every connection,
    # so an action published before a shutdown is never left behind in a send queue, and the
    # reasoning thread hands the message to the socket itself (no queue thread in the latency).
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return rospy.Publisher(topic, kind, queue_size=None)


def _string_list(value) -> list:
    if isinstance(value, str):
        return [s.strip() for s in value.split(",") if s.strip()]
    return [str(v) for v in value]


class Reasoner:
    def __init__(self) -> None:
        if not rospy.has_param("~asl"):
            raise ValueError("~asl (the agent program) is required")
        self.asl = str(rospy.get_param("~asl"))
        self.agent_name = str(rospy.get_param("~agent_name", "0"))
        self.trusted = _string_list(rospy.get_param("~trusted_senders", ["user"]))
        accept_plans = bool(rospy.get_param("~accept_plans", False))
        publish_cycles = bool(rospy.get_param("~publish_cycles", False))
        cycle_while_busy = bool(rospy.get_param("~cycle_while_busy", False))
        keep_up = bool(rospy.get_param("~keep_up", True))

        self.pub_actions = _publisher("actions")
        self.pub_outbox = _publisher("outbox")
        self.pub_perf = _publisher("reasoningPerformance")
        self.pub_cycles = _publisher("~cycles") if publish_cycles else None
        # Loaded before subscribing: a program that fails to load never sees a perception.
        agent = self._build_agent(accept_plans)
        mode = str(rospy.get_param("~perception_mode", "savi"))
        # ROS time stamps arrivals; off /use_sim_time that is the wall clock, read without
        # rospy.Time's objects (twice a perception, on its way to the action)
        clock = time.time if rospy.rostime.is_wallclock() else rospy.get_time
        if mode == "savi":
            self.queue = PerceptionQueue(clock)
        elif mode == "latched":
            self.queue = LatchedPerceptions(float(rospy.get_param("~latch_max_age", 0.25)), clock)
        else:
            raise ValueError(f"~perception_mode must be 'savi' or 'latched', not '{mode}'")
        self.mind = MindTopic(agent, rospy.get_param("~mind_rate", 2.0), rospy.get_param("~mind_keyframe", 20))
        self.loop = SaviLoop(agent, self.queue, on_cycle=self._on_cycle, cycle_while_busy=cycle_while_busy,
                             keep_up=keep_up)
        rospy.on_shutdown(self.queue.close)
        self.cycle_in_callback = bool(rospy.get_param("~cycle_in_callback", True))
        # queue_size=None: rospy keeps every message of a burst; the perception queue batches them.
        self.subs = [rospy.Subscriber("perceptions", String, self._on_perception, queue_size=None, tcp_nodelay=True),
                     rospy.Subscriber("inbox", String, lambda m: agent.arch.inbox.put(m.data),
                                      queue_size=None, tcp_nodelay=True)]
        if self.feedback:
            from mailbot_agent.msg import ActionStatus
            self.subs.append(rospy.Subscriber("action_status", ActionStatus,
                                              lambda m: agent.arch.answer(m.id, m.status, m.reason),
                                              queue_size=None, tcp_nodelay=True))
        rospy.loginfo(f"reasoner: agent '{self.agent_name}' running {self.asl} "
                      f"({len(list(agent.pl))} plans), trusting {', '.join(self.trusted) or 'nobody'}")

    def _on_perception(self, msg: String) -> None:
        source = msg._connection_header.get("callerid", "")
        if not self.cycle_in_callback:
            self.queue.put(msg.data, source)
            return
        self.queue.put(msg.data, source, notify=False)
        if self.loop.offer() is None:   # a cycle was running, or cycles are slow: the loop's thread takes it
            self.queue.notify()

    def _build_agent(self, accept_plans: bool):
        self.feedback = bool(rospy.get_param("~action_feedback", False))
        publish_action = lambda a: self._publish(self.pub_actions, a)  # noqa: E731
        publish_outbox = lambda m: self._publish(self.pub_outbox, m)  # noqa: E731
        logs = dict(warn=rospy.logwarn, info=rospy.loginfo, debug=rospy.logdebug)
        # .wait and .at in ROS time: under /use_sim_time a .wait(1000) lasts a simulated second, as in
        # lockstep, not however much sim time passes in a wall second (3 at the demo's rate factor)
        clock = time.monotonic if rospy.rostime.is_wallclock() else rospy.get_time
        if not self.feedback:
            return build_agent(self.asl, self.agent_name, self.trusted, publish_action, publish_outbox,
                               accept_plans, clock=clock, **logs)
        from mailbot_agent.msg import Action
        timeout = float(rospy.get_param("~action_timeout", 30.0))
        if not timeout > 0:
            raise ValueError(f"~action_timeout must be positive seconds, not {timeout}")
        pub_requests = _publisher("action_requests", Action)
        return build_feedback_agent(self.asl, self.agent_name, self.trusted, publish_action, publish_outbox,
                                    lambda n, a: self._publish(pub_requests, Action(id=n, action=a)),
                                    timeout, clock, accept_plans, **logs)

    @staticmethod
    def _publish(pub: rospy.Publisher, msg) -> None:
        try:
            pub.publish(String(msg) if isinstance(msg, str) else msg)
        except rospy.ROSException as exc:  # only during shutdown: the topic is already closed
            rospy.logdebug(f"not published ({exc}): {msg}")

    def _on_cycle(self, r: CycleReport) -> None:
        self.mind.after_cycle()
        self._publish(self.pub_perf, performance_message(r))
        if self.pub_cycles is not None:
            self._publish(self.pub_cycles, json.dumps({"cycle": r.cycle, "messages": r.messages,
                                                       "arrived": r.arrived, "oldest_age_ms": rounded_ms(r.oldest_age_ms),
                                                       "percepts": list(r.percepts), "mail": list(r.mail),
                                                       "actions": list(r.actions), "sent": list(r.sent),
                                                       "feedback": list(r.feedback),
                                                       "ms": round(r.ms, 3)}))

    def spin(self) -> int:
        return self.loop.run()


def _refusal(err: BaseException) -> str:
    if isinstance(err, AslSyntaxError):
        return f"agent program does not load: {err}"
    if isinstance(err, OSError):
        return f"agent program does not load: {rospy.get_param('~asl')}: cannot read: {err.strerror or err}"
    return str(err)


def _spin(node: Reasoner) -> None:
    # The program, parser and rospy are loaded for good: keep them out of every later GC pass, so
    # collections during the mission stay short (they otherwise land in the action latency's tail).
    gc.freeze()
    cycles = node.spin()
    rospy.loginfo(f"reasoner: stopped after {cycles} cycles")


def main() -> None:
    run_node("reasoner", Reasoner, _spin, refused=(AslSyntaxError, OSError, ValueError), describe=_refusal)

