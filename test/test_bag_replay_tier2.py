"""Tier 2 replay, real ROS: a golden bag's sensor topics played (`rosbag play --clock`) into the real nodes.

sensor_node, battery_translator, navigator, action_translator and the reasoner run under
/use_sim_time (the simulator does not); the bag's line readings, camera frames, charge readings and
inbox are played, paused until every connection of the graph is up; what the reasoner does is
compared with the golden bag's (test/bags/README.md says what and why).
"""
import subprocess
import sys
import threading
import xmlrpc.client
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bag_replay as br  # noqa: E402

TIER2_BAGS = [br.BAG_DIR / "post1_to_post2.bag"]
PERCEPTION = "latched"   # as scripts/make_bags.py recorded them
RATE = 1.0   # the speed it was recorded at: the reasoner -> translator -> navigator loop runs in real time
PLAYER = "/golden_play"

# (node, topic, publisher) connections that must exist before the bag starts playing.
INPUTS = {"/line_sensor/raw": ["/sensor_node"], "/camera/image_raw": ["/sensor_node"],
          "/battery/charge_ratio": ["/battery_translator"], "/inbox": ["/reasoner"]}
CHAIN = [("/reasoner", "/perceptions", "/sensor_node"), ("/reasoner", "/perceptions", "/battery_translator"),
         ("/reasoner", "/perceptions", "/navigator"), ("/navigator", "/postPoint", "/sensor_node"),
         ("/navigator", "/setDestination", "/action_translator"), ("/action_translator", "/actions", "/reasoner"),
         ("/action_translator", "/perceptions", "/sensor_node")]
CLOCKED = ["/sensor_node", "/battery_translator", "/navigator", "/action_translator", "/reasoner"]


def _bus(uri: str, node: str):
    """(direction, peer, topic) of each live connection of `node` (the slave API's getBusInfo)."""
    code, _, node_uri = xmlrpc.client.ServerProxy(uri).lookupNode("/pytest", node)
    if code != 1:
        return set()
    try:
        code, _, info = xmlrpc.client.ServerProxy(node_uri).getBusInfo("/pytest")
    except OSError:
        # a node of that name from an earlier test that died unregistered: the master still has
        # its URI until this test's node of the same name registers
        return set()
    return {(c[2], c[1], c[4]) for c in info if len(c) > 5 and c[5]} if code == 1 else set()


def _missing_connections(uri: str):
    missing = []
    player = _bus(uri, PLAYER)
    # The player's outbound connections name the subscriber's node (roscpp: "i"/"o" and a caller id).
    out = {(peer, topic) for d, peer, topic in player if d == "o"}
    for topic, subs in INPUTS.items():
        missing += [f"{PLAYER} -> {s} on {topic}" for s in subs if (s, topic) not in out]
    missing += [f"{PLAYER} -> {s} on /clock" for s in CLOCKED if (s, "/clock") not in out]
    for node, topic, pub in CHAIN:
        # rospy names an inbound connection's peer by the publisher's URI, an outbound one by its name
        code, _, pub_uri = xmlrpc.client.ServerProxy(uri).lookupNode("/pytest", pub)
        bus = _bus(uri, node)
        if ("i", pub, topic) not in bus and ("i", pub_uri, topic) not in bus:
            missing.append(f"{pub} -> {node} on {topic}")
    return missing


@pytest.fixture
def sim_time(ros_master, rospy_node):
    """/use_sim_time for the nodes this test starts, removed afterwards (the master is the session's)."""
    rospy_node.set_param("/use_sim_time", True)
    try:
        yield
    finally:
        rospy_node.delete_param("/use_sim_time")


class Listener:
    """The chain's outputs, stamped with the played clock (so they compare with the bag's times)."""

    def __init__(self, rospy):
        from rosgraph_msgs.msg import Clock
        from std_msgs.msg import String
        self.lock = threading.Lock()
        self.now = 0.0
        self.got = {"/actions": [], "/outbox": [], "/perceptions": []}
        self.subs = [rospy.Subscriber("/clock", Clock, self._clock, queue_size=100)]
        for topic in self.got:
            self.subs.append(rospy.Subscriber(topic, String, lambda m, t=topic: self._add(t, m.data),
                                              queue_size=None, tcp_nodelay=True))

    def _clock(self, msg):
        self.now = msg.clock.to_sec()

    def _add(self, topic, text):
        with self.lock:
            self.got[topic].append(br.Item(self.now, text))

    def items(self, topic):
        with self.lock:
            return list(self.got[topic])

    def close(self):
        for s in self.subs:
            s.unregister()


@pytest.mark.parametrize("bag_path", TIER2_BAGS, ids=[b.stem for b in TIER2_BAGS])
def test_replayed_sensors_make_the_real_nodes_act_as_recorded(bag_path, ros_master, rospy_node, sim_time,
                                                              nodes, wait):
    golden = br.read_bag(bag_path, skip=("/tf", "/camera/image_raw"))
    mp = str(br.MAP)
    procs = [nodes.rosrun("mailbot_perception", "sensor_node", map=mp, line_backend="topic", camera="topic"),
             nodes.rosrun("mailbot_perception", "battery_translator"),
             nodes.rosrun("mailbot_perception", "navigator", map=mp),
             nodes.rosrun("mailbot_actions", "action_translator"),
             nodes.rosrun("mailbot_agent", "reasoner", asl=str(br.ASL), perception_mode=PERCEPTION)]
    listener = Listener(rospy_node)
    try:
        player = nodes.run("rosbag", "play", "--clock", "--pause", "-r", str(RATE), str(bag_path),
                           "--topics", *br.SENSOR_TOPICS, f"__name:={PLAYER.lstrip('/')}", name="rosbag_play",
                           stdin=subprocess.PIPE)
        # The known trap: play before the subscribers are connected and the first messages are lost.
        assert wait(lambda: not _missing_connections(ros_master.uri) or any(p.poll() is not None for p in procs),
                    40.0), f"connections not up: {_missing_connections(ros_master.uri)}"
        assert all(p.poll() is None for p in procs), [str(p.log_path) for p in procs if p.poll() is not None]
        me = rospy_node.get_name()
        assert wait(lambda: {("o", me, "/actions"), ("o", me, "/outbox")} <= _bus(ros_master.uri, "/reasoner"), 10.0), \
            "this test's listener is not connected to the reasoner"
        # A space on its stdin unpauses the player (std_srvs, for its pause service, is not installed).
        player.stdin.write(b" ")
        player.stdin.flush()
        duration = golden.messages[-1].t - golden.start
        assert wait(lambda: player.poll() is not None, duration / RATE + 30.0), "rosbag play did not finish"
        assert player.returncode == 0, f"rosbag play exited with {player.returncode}; see {player.log_path}"
        recorded_actions = br.actions_of(golden.on("/actions"))
        wait(lambda: len(listener.items("/actions")) >= len(recorded_actions), 3.0)
    finally:
        listener.close()

    replayed = listener.items("/actions")
    outbox = [it.text for it in listener.items("/outbox")]
    failures = []
    # Consecutive repeats collapsed: with latched perceptions a direction(unknown,unknown) seen for one
    # more cycle asks for the same destination again, or not, by a few ms of timing.
    br.check("actions other than drive (setDestination, turn, station; repeats collapsed), in order",
             br.collapse(br.milestones(recorded_actions)), br.collapse(br.milestones(replayed)), golden.start, failures, expected_name="golden bag", actual_name="replay")
    # The plans' milestones, in order (the path-following drives depend on how perceptions were
    # batched into cycles in real time, so they are not compared one by one).
    updates = lambda items: [br.Item(it.t, br.mail_update(it.text)) for it in items  # noqa: E731
                             if br.mail_update(it.text) is not None]
    br.check("outbox mailUpdate milestones", updates(br.actions_of(golden.on("/outbox"))),
             updates(listener.items("/outbox")), golden.start, failures, expected_name="golden bag",
             actual_name="replay", width=80)
    # The post points perceived, repeats collapsed. (Not the navigator's answers: whether it answers
    # for the new destination before the robot leaves a post depends on the real-time round trip
    # reasoner -> action_translator -> navigator; tier 1 checks the navigator message by message.)
    for functor in ("postPoint",):
        pick = lambda items: br.collapse([br.Item(it.t, lit) for it in items  # noqa: E731
                                          for lit in br.literals_of(it.text, functor)])
        br.check(f"{functor} perceptions, consecutive repeats collapsed", pick(br.actions_of(golden.on("/perceptions"))),
                 pick(listener.items("/perceptions")), golden.start, failures, expected_name="golden bag",
                 actual_name="replay")
    # every golden bag is a delivery (scripts/make_bags.py): one that lost it would check nothing here
    delivered = [m.value for m in golden.on("/outbox") if "mailUpdate(delivered," in (br.mail_update(m.value) or "")]
    assert delivered, f"{bag_path.name}: the golden run never delivered; record it again"
    if not any("mailUpdate(delivered," in (br.mail_update(m) or "") for m in outbox):
        failures.append(f"the golden run reported {delivered[0]}; the replay never did "
                        f"(last outbox: {outbox[-3:]})")
    assert not failures, "\n\n".join(failures)
