"""traffic_manager and two robots' navigators (~traffic) on a real master, driven through the
navigators' own inputs (setDestination, postPoint): a wait, a grant, a deadlock broken."""
import uuid

from std_msgs.msg import String


class Robot:
    """One navigator in namespace NS/NAME: its inputs, and the perceptions it answers with."""

    def __init__(self, rospy, nodes, ns, name, destination, wait):
        self.name, self.wait = name, wait
        self.proc = nodes.run("rosrun", "mailbot_perception", "navigator", f"__ns:={ns}/{name}",
                              f"_traffic:={ns}/traffic_manager", name=f"navigator_{name}")
        self.answers = []
        self.sub = rospy.Subscriber(f"{ns}/{name}/perceptions", String, lambda m: self.answers.append(m.data),
                                    queue_size=100)
        self.dest = rospy.Publisher(f"{ns}/{name}/setDestination", String, queue_size=10, latch=True)
        self.post = rospy.Publisher(f"{ns}/{name}/postPoint", String, queue_size=10)
        self.destination = destination
        self.dest.publish(String(destination))

    def at(self, current, previous, expect):
        """Report the robot at `current` (as sensor_node does, again and again while it stands there)
        until the navigator answers `expect`; the answers seen meanwhile. Only an answer to these post
        points counts (the one before may be the same: a robot waiting twice, turning left twice)."""
        start = len(self.answers)

        def answered():
            self.post.publish(String(f"postPoint({current},{previous})"))
            return len(self.answers) > start and self.answers[-1:] == [f"direction({self.destination},{expect})"]
        assert self.wait(answered, 20, period=0.2), (self.name, current, expect, self.answers[start:][-5:])
        return self.answers[start:]

    def close(self):
        self.sub.unregister()


def test_two_navigators_wait_are_granted_and_a_deadlock_is_broken(rospy_node, nodes, wait):
    ns = "/t" + uuid.uuid4().hex[:8]
    tm = nodes.run("rosrun", "mailbot_service", "traffic_manager", f"__ns:={ns}", name="traffic_manager")
    events = []
    sub = rospy_node.Subscriber(f"{ns}/traffic_manager/events", String, lambda m: events.append(m.data),
                                queue_size=100)
    r1 = Robot(rospy_node, nodes, ns, "mailbot1", "post4", wait)
    r2 = Robot(rospy_node, nodes, ns, "mailbot2", "post1", wait)
    r1.at("post1", "unknown", "forward")                  # granted post1 -> post2
    r2.at("post4", "unknown", "forward")                  # granted post4 -> post3
    r1.at("post2", "post1", "wait")                       # post3 is mailbot2's
    assert wait(lambda: any(e.startswith("wait mailbot1: ") and "post3 is held by mailbot2" in e for e in events), 10), events
    # mailbot2 at post3 wants post2, where mailbot1 stands: a cycle; mailbot2 backs off to post5
    r2.at("post3", "post4", "forward")
    assert wait(lambda: any(e.startswith("deadlock mailbot2: ") and "broken" in e for e in events), 10), events
    deadlock = next(e for e in events if e.startswith("deadlock"))
    assert "mailbot2 back off post3 -> post5" in deadlock
    r2.at("post5", "post3", "wait")                       # post3 went to mailbot1, who asked first
    r1.at("post2", "post1", "left")                       # granted: on to post3
    r1.at("post3", "post2", "right")
    r1.at("post4", "post3", "arrived")
    r2.at("post5", "post3", "behind")                     # post3 is free again
    r2.at("post3", "post5", "right")
    r2.at("post2", "post3", "right")
    r2.at("post1", "post2", "arrived")
    assert sum(e.startswith("deadlock") for e in events) == 1
    assert tm.poll() is None and r1.proc.poll() is None and r2.proc.poll() is None
    for r in (r1, r2):
        r.close()
    sub.unregister()


def test_a_navigator_steps_back_for_a_robot_parked_in_the_dead_end_it_goes_to_and_goes_in_once_it_is_out(
        rospy_node, nodes, wait):
    # mailbot2 parked on post4 (a dead end: its only way out is post3); mailbot1 comes to post3 for
    # post4: it steps back to post5 (an event says who for whom), waits there until mailbot2 is out
    ns = "/t" + uuid.uuid4().hex[:8]
    tm = nodes.run("rosrun", "mailbot_service", "traffic_manager", f"__ns:={ns}", name="traffic_manager")
    events = []
    sub = rospy_node.Subscriber(f"{ns}/traffic_manager/events", String, lambda m: events.append(m.data),
                                queue_size=100)
    r1 = Robot(rospy_node, nodes, ns, "mailbot1", "post4", wait)
    r2 = Robot(rospy_node, nodes, ns, "mailbot2", "post4", wait)
    r2.at("post4", "post3", "arrived")                    # parked on post4
    r1.at("post1", "unknown", "forward")
    r1.at("post2", "post1", "left")
    r1.at("post3", "post2", "left")                       # back to post5, not on to post4
    assert wait(lambda: any(e.startswith("step_back mailbot1: mailbot1 steps back post3 -> post5 for mailbot2")
                            for e in events), 10), events
    assert wait(lambda: any(e.startswith("give_way mailbot2: ") and "move to post2" in e for e in events), 10), events
    r1.at("post5", "post3", "wait")                       # post3 is held for mailbot2's way out
    r2.destination = "post2"                              # as the dispatcher's goTo(post2) would
    r2.dest.publish(String("post2"))
    r2.at("post4", "post3", "behind")
    r1.at("post5", "post3", "wait")                       # mailbot2 is on its way through post3
    r2.at("post3", "post4", "left")
    r2.at("post2", "post3", "arrived")
    r1.at("post5", "post3", "behind")                     # mailbot2 is out: in it goes
    r1.at("post3", "post5", "forward")
    r1.at("post4", "post3", "arrived")
    assert sum(e.startswith("step_back") for e in events) == 1
    assert tm.poll() is None and r1.proc.poll() is None and r2.proc.poll() is None
    for r in (r1, r2):
        r.close()
    sub.unregister()


def test_a_bad_reservation_is_refused_with_the_reason_and_the_manager_goes_on(rospy_node, nodes, wait):
    from mailbot_perception.srv import Reserve
    ns = "/t" + uuid.uuid4().hex[:8]
    tm = nodes.run("rosrun", "mailbot_service", "traffic_manager", f"__ns:={ns}", name="traffic_manager")
    rospy_node.wait_for_service(f"{ns}/traffic_manager/reserve", timeout=30)
    reserve = rospy_node.ServiceProxy(f"{ns}/traffic_manager/reserve", Reserve)
    bad = reserve(robot="mailbot1", at="post1", next="post3", destination="post4")
    assert not bad.granted and "no edge post1-post3" in bad.error
    bad = reserve(robot="mailbot1", at="lab", next="", destination="")
    assert not bad.granted and "'lab' is not a post of map 'analogue'" in bad.error
    good = reserve(robot="mailbot1", at="post1", next="post2", destination="post4")
    assert good.granted and good.next == "post2" and good.error == ""
    other = reserve(robot="mailbot2", at="post3", next="post2", destination="post1")
    assert not other.granted and "post2 is held by mailbot1" in other.reason
    nodes.stop(tm)
    assert tm.returncode == 0


def test_a_navigator_whose_traffic_manager_does_not_answer_makes_its_robot_wait(rospy_node, nodes, wait):
    ns = "/t" + uuid.uuid4().hex[:8]
    robot = Robot(rospy_node, nodes, ns, "mailbot1", "post4", wait)     # no traffic_manager in ns
    robot.at("post1", "unknown", "wait")
    assert "traffic manager " + f"{ns}/traffic_manager/reserve unreachable" in robot.proc.log_path.read_text()
    # the manager comes up: the next post point is granted
    nodes.run("rosrun", "mailbot_service", "traffic_manager", f"__ns:={ns}", name="traffic_manager")
    robot.at("post1", "unknown", "forward")
    robot.close()


def asks_sub_ready(subs):
    return all(s.get_num_connections() > 0 for s in subs)


def test_a_parked_robot_with_no_way_round_is_sent_aside_by_the_dispatcher(rospy_node, nodes, wait, tmp_path):
    """traffic_manager's ~give_way reaches the dispatcher (~traffic), which sends the idle robot goTo."""
    from std_msgs.msg import Float32
    from mailbot_perception.maps import maps_dir
    from mailbot_perception.srv import Reserve
    from mailbot_service.msg import GiveWay
    ns, name = "/t" + uuid.uuid4().hex[:8], "gw" + uuid.uuid4().hex[:6]
    tunnels = str(maps_dir() / "tunnels.yaml")
    nodes.run("rosrun", "mailbot_service", "traffic_manager", f"__ns:={ns}", f"_map:={tunnels}",
              name="traffic_manager")
    nodes.run("rosrun", "mailbot_service", "dispatcher", f"__ns:={ns}", f"_map:={tunnels}", f"_robots:={name}",
              f"_db:={tmp_path / 'requests.db'}", f"_traffic:={ns}/traffic_manager", name="dispatcher")
    inbox, asks = [], []
    subs = [rospy_node.Subscriber(f"/{name}/inbox", String, lambda m: inbox.append(m.data), queue_size=100),
            rospy_node.Subscriber(f"{ns}/traffic_manager/give_way", GiveWay, asks.append, queue_size=10)]
    post = rospy_node.Publisher(f"/{name}/postPoint", String, queue_size=10)
    battery = rospy_node.Publisher(f"/{name}/battery/charge_ratio", Float32, queue_size=10)

    def sent_aside():   # the robot says where it is (as sensor_node does, again and again) until it is sent
        post.publish(String("postPoint(t00,t01)"))
        battery.publish(Float32(0.9))
        return any(f",dispatcher,achieve,{name},goTo(t10,1)>" in m for m in inbox)
    assert wait(lambda: asks_sub_ready(subs), 30)
    rospy_node.wait_for_service(f"{ns}/traffic_manager/reserve", timeout=30)
    reserve = rospy_node.ServiceProxy(f"{ns}/traffic_manager/reserve", Reserve)
    assert reserve(robot=name, at="t00", next="", destination="").granted
    answer = reserve(robot="waiter", at="t01", next="t00", destination="mailroom")
    assert not answer.granted and f"asked {name} to give way to t10" in answer.reason
    assert wait(sent_aside, 30, period=0.3), inbox
    assert {(a.robot, a.to, a.waiter) for a in asks} == {(name, "t10", "waiter")}   # said again while it stands
    for s in subs:
        s.unregister()
