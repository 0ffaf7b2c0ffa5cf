"""ROS node `dispatcher`: the mail service's queue and dispatcher (mailbot_service.dispatch) on the ROS graph.

Every request and state change is committed to SQLite (`~db`) before the robots are told anything.
A database it cannot use (not SQLite, damaged, unreadable, a newer schema) stops the node with one
fatal line naming the file and why; it never starts over with an empty queue.

:ROS Parameters:
    ~db (str, $ROS_HOME/mailbot_service/requests.db): the request store.
    ~map (str, maps/analogue.yaml): the map (posts that may be asked for, A* trip costs, docks).
    ~robots (list of str, [mailbot1]): the fleet; robot R's graph runs in namespace /R with agent name R.
    ~robot_timeout (float, 60.0): s (wall time) without a message from a robot before it is marked lost.
    ~drain_per_cost (float, 0.02): charge ratio a robot uses per unit of A* cost.
    ~reserve (float, 0.15): charge ratio that must be left after a trip and the way to the nearest dock.
    ~speed (float, 0.25): A* cost units per second, for the estimated times of pick-up and delivery.
    ~max_attempts (int, 3): assignments of one request before it is failed.
    ~full (float, 0.99): where a charge ends (the battery translator's battery(full)).
    ~aside_timeout (float, 300.0): s a robot sent off another's way may take before it has missions again.
    ~in_the_way (float, 4.0): A* cost added per other robot standing on a robot's way to the sender.
    ~wait_for_busy (bool, true): a request waits for a busy robot that gets to its sender sooner.
    ~stop_cost (float, 2.0): cost of a stop at a post (pick-up, delivery), for a busy robot's time left.
    ~lookahead (int, 4): queued requests looked at when the oldest waits for a busy robot, or when one
        robot only is idle (it takes the one whose sender is nearest).
    ~max_skips (int, 2): times an older request may be passed over for a nearer one.
    (Each is mailbot_service.dispatch.Config's field of that name; a value of the wrong type or out of
    range stops the node with the reason.)
    ~traffic (str, /traffic_manager): the traffic manager whose give-way asks it follows ("": none).
:Subscribes:
    /R/outbox (std_msgs/String): the robot's progress broadcasts and answers to the dispatcher's askOne.
    /R/battery/charge_ratio (std_msgs/Float32), /R/postPoint (std_msgs/String): where it is, its charge.
    <traffic>/give_way (mailbot_service/GiveWay): an idle robot parked on another's way is sent off it
        (``achieve goTo(P,1)``); it takes no mission until it reports it arrived.
:Publishes:
    /R/inbox (std_msgs/String): ``<mN,dispatcher,achieve,R,collectAndDeliverMail(S,R)>``, ``tell
        dockStation(D)``, ``unachieve`` (cancel), ``askOne mailMission(S,R)`` / ``haveMail`` (reconciling).
    ~request_states (mailbot_service/RequestStates, latched): the requests that changed; the first
        message after a start has every open request.
:Services:
    ~request (mailbot_service/Request), ~cancel (mailbot_service/Cancel), ~list (mailbot_service/List).
"""
import os
import time
import warnings
from collections import defaultdict, deque
from dataclasses import fields
from pathlib import Path
from typing import Deque, Dict, List

import rosgraph
import rospy
from std_msgs.msg import Float32, String

from mailbot_common.node_main import run_node, until_stopped
from mailbot_perception.maps import MapError, default_map_path, load_map
from mailbot_perception.navigation import parse_post_point
from mailbot_service.batching import Batcher
from mailbot_service.dispatch import Config, Dispatcher, Send
from mailbot_service.model import Priority, Request, ServiceError, parse_states
from mailbot_service.msg import GiveWay, RequestState, RequestStates
from mailbot_service.protocol import MessageIds, RobotLink, apply_outbox, inbox_text
from mailbot_service.srv import Cancel, CancelResponse, List as ListSrv, ListResponse, Request as RequestSrv, RequestResponse
from mailbot_service.store import RequestStore, StoreError


STEP_S = 0.5            # the clock's period: lost robots, questions, queued messages
WATCH_PERIOD_S = 2.0    # how often the master is asked where each reasoner is
ASK_AGAIN_S = 10.0      # a robot that has not answered the dispatcher's questions is asked again
SERVICE_TIMEOUT_S = 10.0


def default_db() -> str:
    home = os.environ.get("ROS_HOME", str(Path.home() / ".ros"))
    return str(Path(home) / "mailbot_service" / "requests.db")


def state_msg(r: Request) -> RequestState:
    return RequestState(id=r.id, sender=r.sender, receiver=r.receiver, requester=r.requester,
                        priority=r.priority.value, created=r.created, updated=r.updated, state=r.state.value,
                        robot=r.robot or "", attempts=r.attempts, eta_pickup=r.eta_pickup or 0.0,
                        eta_delivery=r.eta_delivery or 0.0, returning=r.returning,
                        reason=r.history[-1].reason if r.history else "")


def _string_list(value) -> List[str]:
    if isinstance(value, str):
        return [s.strip() for s in value.replace(",", " ").split() if s.strip()]
    return [str(v) for v in value]


class DispatcherNode:
    def __init__(self) -> None:
        config = Config.from_params(lambda name, default: rospy.get_param(f"~{name}", default), track_reasoners=True)
        world = load_map(rospy.get_param("~map", str(default_map_path())))
        self.db_path = str(rospy.get_param("~db", default_db()))
        robots = _string_list(rospy.get_param("~robots", ["mailbot1"]))
        self.store = RequestStore(self.db_path)
        self.core = Dispatcher(self.store, world, robots, config, time.time())
        self.batcher = Batcher(self.store, self._deliver, self._publish_changes)
        self.new_id = MessageIds()
        self.links = {name: RobotLink(name) for name in robots}
        self.outgoing: Dict[str, Deque[str]] = defaultdict(deque)
        self.asked_at: Dict[str, float] = {}
        self.ticked_at = 0.0
        # before any question: whether each reasoner is still the process the store saw tells a
        # mission it finished while the dispatcher was down from one it forgot
        self._reasoners_seen(self._lookup_reasoners(time.time()), time.time())
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")   # synchronous: a message is on the wire when publish() returns
            self.inboxes = {n: rospy.Publisher(f"/{n}/inbox", String, queue_size=None) for n in robots}
        self.states_pub = rospy.Publisher("~request_states", RequestStates, queue_size=100, latch=True)
        self.states_pub.publish(RequestStates([state_msg(r) for r in self.core.open.values()]))
        self.core.take_changed()
        for n in robots:
            rospy.Subscriber(f"/{n}/outbox", String, self._on_outbox, n, queue_size=None)
            rospy.Subscriber(f"/{n}/battery/charge_ratio", Float32, self._on_battery, n, queue_size=1)
            rospy.Subscriber(f"/{n}/postPoint", String, self._on_post, n, queue_size=10)
        traffic = str(rospy.get_param("~traffic", "/traffic_manager")).rstrip("/")
        if traffic:
            rospy.Subscriber(f"{traffic}/give_way", GiveWay, self._on_give_way, queue_size=100)
        rospy.Service("~request", RequestSrv, self._request)
        rospy.Service("~cancel", Cancel, self._cancel)
        rospy.Service("~list", ListSrv, self._list)
        rospy.loginfo(f"dispatcher: {len(self.core.open)} open requests in {self.db_path}; fleet {', '.join(robots)}")
        rospy.loginfo("dispatcher: " + ", ".join(f"{f.name}={getattr(self.core.config, f.name)}" for f in fields(config)))

    # -- events: run one at a time by the batcher, committed, then their messages go out -------------
    def _deliver(self, sends: List[Send]) -> None:
        for s in sends:
            self.outgoing[s.robot].append(inbox_text(s, self.new_id()))
        self._flush()

    def _publish_changes(self) -> None:
        changed = self.core.take_changed()
        if changed:
            self.states_pub.publish(RequestStates([state_msg(r) for r in changed]))

    def _flush(self) -> None:
        # only once the robot's reasoner listens: a message published to nobody is lost
        for name, queue in self.outgoing.items():
            pub = self.inboxes[name]
            while queue and pub.get_num_connections() > 0:
                text = queue.popleft()
                pub.publish(String(text))
                rospy.logdebug(f"dispatcher -> {name}: {text}")

    def _robot_event(self, topic: str, event) -> None:
        def run(now: float):
            try:
                return None, event(now)
            except ValueError as err:   # MessageError, WireError, ServiceError: logged, as nobody waits for it
                rospy.logwarn(f"dispatcher: {topic}: {err}")
                return None, []
        self.batcher.submit(run)

    def _on_outbox(self, msg: String, name: str) -> None:
        self._robot_event(f"/{name}/outbox", lambda now: apply_outbox(self.core, self.links[name], msg.data, now))

    def _on_battery(self, msg: Float32, name: str) -> None:
        ratio = min(1.0, max(0.0, float(msg.data)))
        self._robot_event(f"/{name}/battery/charge_ratio", lambda now: self.core.robot_seen(name, now, battery=ratio))

    def _on_post(self, msg: String, name: str) -> None:
        def seen(now: float):
            current, _ = parse_post_point(msg.data)
            return self.core.robot_seen(name, now, post=current)
        self._robot_event(f"/{name}/postPoint", seen)

    def _on_give_way(self, msg: GiveWay) -> None:
        if msg.robot not in self.links:
            return   # another fleet's robot on the same traffic manager
        rospy.loginfo(f"dispatcher: {msg.robot} asked to give way: {msg.reason}")
        self._robot_event("give_way", lambda now: self.core.give_way(msg.robot, msg.to, msg.waiter, now))

    # -- services: answered once the change is committed -----------------------------------------------
    def _request(self, req) -> RequestResponse:
        priority = Priority.URGENT if req.urgent else Priority.NORMAL
        try:
            r = self.batcher.call(lambda now: self.core.request(req.sender, req.receiver, req.requester or "anonymous",
                                                                priority, now), SERVICE_TIMEOUT_S)
        except (ServiceError, TimeoutError) as err:
            return RequestResponse(ok=False, error=str(err))
        return RequestResponse(ok=True, error="", request=state_msg(self.store.get(r.id)))

    def _cancel(self, req) -> CancelResponse:
        try:
            r = self.batcher.call(lambda now: self.core.cancel(req.id, req.requester or "anonymous", now),
                                  SERVICE_TIMEOUT_S)
        except (ServiceError, TimeoutError) as err:
            return CancelResponse(ok=False, error=str(err))
        return CancelResponse(ok=True, error="", request=state_msg(r))

    def _list(self, req) -> ListResponse:
        try:
            states = parse_states(req.states)
        except ServiceError as err:
            return ListResponse(ok=False, error=str(err))
        return ListResponse(ok=True, error="", requests=[state_msg(r) for r in self.store.all(states)])

    # -- the clock: lost robots, restarted reasoners, questions, queued messages ------------------------
    def step(self) -> None:
        self.batcher.run_once(STEP_S / 5)
        now = time.time()
        if now - self.ticked_at < STEP_S:
            return
        self.ticked_at = now
        reasoners = self._lookup_reasoners(now) if now - self.watched_at >= WATCH_PERIOD_S else {}
        self.batcher.submit(lambda t: (None, self._tick(t, reasoners)))
        self._flush()

    def _tick(self, now: float, reasoners: Dict[str, str]) -> List[Send]:
        self._reasoners_seen(reasoners, now)
        sends = self.core.tick(now)
        for name, robot in self.core.robots.items():
            if robot.lost and self.outgoing[name]:
                # its request went to another robot: an old mission delivered when it is back would
                # have the mail collected twice
                rospy.logwarn(f"dispatcher: {name} is lost; dropping {len(self.outgoing[name])} unsent messages")
                self.outgoing[name].clear()
        for name in self.core.needs_reconcile():
            link = self.links[name]
            if not link.asking or now - self.asked_at.get(name, 0.0) > ASK_AGAIN_S:
                self.asked_at[name] = now
                for s, mid in link.questions(self.new_id):
                    self.outgoing[name].append(inbox_text(s, mid))
        return sends

    def _lookup_reasoners(self, now: float) -> Dict[str, str]:
        """Where each robot's reasoner answers (XML-RPC URI), for those the master knows."""
        self.watched_at = now
        master = rosgraph.Master(rospy.get_name())
        found = {}
        for name in self.links:
            try:
                found[name] = master.lookupNode(f"/{name}/reasoner")
            except (rosgraph.MasterError, OSError):
                continue
        return found

    def _reasoners_seen(self, reasoners: Dict[str, str], now: float) -> None:
        # a reasoner at a new URI is a new process, which has forgotten its mission: the core asks it
        for name, uri in reasoners.items():
            before = self.core.robots[name].reconciled
            known = self.core.robots[name].same_reasoner
            self.core.reasoner_seen(name, uri, now)
            if known is None:
                same = self.core.robots[name].same_reasoner
                rospy.loginfo(f"dispatcher: {name}'s reasoner is at {uri}"
                              + (" (the same process as before)" if same else ""))
            if before and not self.core.robots[name].reconciled:
                rospy.loginfo(f"dispatcher: {name}'s reasoner restarted ({uri}); asking it what it knows")
                self.links[name].asked.clear()


def _spin(node: DispatcherNode) -> None:
    # wall time, not rospy.Rate: under /use_sim_time the clock may not run (no simulator yet)
    until_stopped(node.step)
    node.batcher.wake()
    node.store.close()


def _refusal(err: BaseException) -> str:
    if isinstance(err, StoreError):
        return f"cannot use the request store: {err}"
    return str(err)


def main() -> None:
    run_node("dispatcher", DispatcherNode, _spin, refused=(StoreError, MapError, ServiceError, ValueError),
             describe=_refusal)
