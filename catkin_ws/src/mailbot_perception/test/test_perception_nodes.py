"""The perception nodes on a real master: recorded line readings and rendered QR frames in, perceptions out."""
import math
import uuid

import cv2
import pytest

from mailbot_testing.qr_scene import draw_qr_frame

REPO_MAPS = __import__("pathlib").Path(__file__).resolve().parents[4] / "maps"


def _ns():
    return "/t" + uuid.uuid4().hex[:8]


class Recorder:
    def __init__(self, rospy, topic, msg_type):
        self.msgs = []
        self.sub = rospy.Subscriber(topic, msg_type, self.msgs.append, queue_size=100)

    def texts(self):
        return [m.data for m in self.msgs]

    def close(self):
        self.sub.unregister()


def _dedup(items):
    out = []
    for x in items:
        if not out or out[-1] != x:
            out.append(x)
    return out


def _connected(wait, *pubs):
    assert wait(lambda: all(p.get_num_connections() > 0 for p in pubs), 15), "node did not subscribe"


def _prime(pub, msg, recorder, wait):
    """Publish until the node answers: a new connection is usable on the publisher's side a little
    after the subscriber sees it, and a message sent in between is lost. How many answers are
    still on their way is unknown: callers tell them from what follows by their content."""
    def answered():
        pub.publish(msg)
        return bool(recorder.msgs)
    assert wait(answered, 15, period=0.1), "node never answered"


def _image(rospy, grey, encoding="mono8"):
    from sensor_msgs.msg import Image
    img = grey if encoding == "mono8" else cv2.cvtColor(grey, cv2.COLOR_GRAY2BGR if encoding == "bgr8" else cv2.COLOR_GRAY2RGB)
    h, w = grey.shape
    channels = 1 if encoding == "mono8" else 3
    return Image(height=h, width=w, encoding=encoding, is_bigendian=0, step=w * channels, data=img.tobytes())


def test_battery_translator_turns_charge_into_perceptions(rospy_node, nodes, wait):
    from std_msgs.msg import Float32, String
    ns = _ns()
    proc = nodes.rosrun("mailbot_perception", "battery_translator", f"__ns:={ns}")
    out = Recorder(rospy_node, f"{ns}/perceptions", String)
    pub = rospy_node.Publisher(f"{ns}/battery/charge_ratio", Float32, queue_size=10)
    _connected(wait, pub)
    _prime(pub, Float32(0.5), out, wait)                  # answered battery(ok), maybe several times
    # draining to low; then the garbage a tired Create reports (nan, -0.2, 1.5, and 0.9 and 0.0, possible
    # ratios but not a moment after 0.24), then the true charge again (9 messages: the queues hold 10)
    for value in (0.42, 0.33, 0.24, math.nan, -0.2, 1.5, 0.9, 0.0, 0.31):
        pub.publish(Float32(value))
    assert wait(lambda: out.texts().count("battery(low)") == 1 and out.texts()[-1] == "battery(ok)", 15), \
        out.texts()
    texts = out.texts()
    first = texts.index("battery(low)")
    assert set(texts[:first]) == {"battery(ok)"}
    # one connection, in order: the refused values made nothing in between
    assert texts[first:] == ["battery(low)", "battery(ok)"]
    out.close()
    nodes.stop(proc)
    log = proc.log_path.read_text()
    assert "not a number" in log and "jump 240 -> 900" in log   # each kind of refusal logged (at most every 10 s)
    assert "not in [0, 1]" in log


# One step of a recorded drive on the analogue map: (raw line reading, what the camera sees, the
# perception expected). Each step changes one thing, so no tick can mix two steps.
FLOOR = None
DRIVE = [
    ((1, 0, 1), FLOOR, "line(center)"),
    ((1, 0, 1), ("post4", 320, 240, "mono8", 10.0), "line(center) postPoint(post4,unknown)"),
    ((1, 0, 1), FLOOR, "line(center)"),
    ((1, 1, 0), FLOOR, "line(right)"),
    ((0, 1, 1), FLOOR, "line(left)"),
    ((1, 0, 1), FLOOR, "line(center)"),
    ((1, 0, 1), ("https://example.com/menu", 320, 240, "mono8", -20.0), "line(center)"),  # not a post
    ((1, 0, 1), ("post3", 640, 480, "bgr8", 35.0), "line(center) postPoint(post3,post4)"),
    ((0, 0, 0), ("post3", 640, 480, "bgr8", 35.0), "line(across) postPoint(post3,post4)"),
    ((0, 0, 0), ("post3", 320, 240, "yuv422", 0.0), "line(across)"),   # a bad frame: skipped
    ((0, 0, 0), FLOOR, "line(across)"),
    ((1, 1, 1), FLOOR, "line(lost)"),
    ((1, 1, 1), ("post2", 320, 240, "rgb8", -40.0), "line(lost) postPoint(post2,post3)"),
]


def _frame_msg(rospy, view, step):
    if view is None:
        return _image(rospy, draw_qr_frame(None, seed=step))
    text, w, h, enc, angle = view
    grey = draw_qr_frame(text, width=w, height=h, size=0.45 * h, rotation_deg=angle, tilt=0.25, seed=step)
    if enc == "yuv422":
        from sensor_msgs.msg import Image
        return Image(height=h, width=w, encoding=enc, step=2 * w, data=bytes(2 * w * h))
    return _image(rospy, grey, enc)


def test_sensor_node_turns_a_recorded_drive_into_perceptions(rospy_node, nodes, wait):
    from sensor_msgs.msg import Image
    from std_msgs.msg import String, UInt8MultiArray
    ns = _ns()
    # Readings and frames are re-sent until each step's perception shows; the timeouts are long so
    # that a slow machine cannot age a step's reading or frame out between two of them.
    proc = nodes.rosrun("mailbot_perception", "sensor_node", f"__ns:={ns}", line_timeout=30.0,
                        frame_timeout=30.0)
    perceptions = Recorder(rospy_node, f"{ns}/perceptions", String)
    points = Recorder(rospy_node, f"{ns}/postPoint", String)
    raw = rospy_node.Publisher(f"{ns}/line_sensor/raw", UInt8MultiArray, queue_size=1)
    cam = rospy_node.Publisher(f"{ns}/camera/image_raw", Image, queue_size=1)
    _connected(wait, raw, cam)
    assert wait(lambda: perceptions.sub.get_num_connections() > 0 and points.sub.get_num_connections() > 0, 10)
    frames = [_frame_msg(rospy_node, view, i) for i, (_, view, _) in enumerate(DRIVE)]
    for i, (reading, _view, expected) in enumerate(DRIVE):
        start = len(perceptions.msgs)

        def shown():
            raw.publish(UInt8MultiArray(data=bytes(reading)))
            cam.publish(frames[i])
            if i == 3 and "line reading values must be 0" not in proc.log_path.read_text():
                # junk: skipped, logged once. Sent until logged: a queue of one may drop it for
                # the reading sent after it.
                raw.publish(UInt8MultiArray(data=bytes([1, 7, 1])))
                raw.publish(UInt8MultiArray(data=bytes(reading)))
                return False
            if i == 6 and "marks no post" not in proc.log_path.read_text():
                return False   # same perception as the step before: only the log says it was decoded
            return expected in perceptions.texts()[start:]
        assert wait(shown, 30, period=0.1), (i, expected, perceptions.texts()[start:])
    perceptions.close()
    points.close()
    nodes.stop(proc)
    # a tick reads the newest reading and frame; each step changes one of them, so every message is
    # one step's perception or the next one's
    assert _dedup(perceptions.texts()) == _dedup([e for _, _, e in DRIVE])
    assert _dedup(points.texts()) == ["postPoint(post4,unknown)", "postPoint(post3,post4)", "postPoint(post2,post3)"]
    log = proc.log_path.read_text()
    assert log.count("line reading values must be 0") == 1, log      # logged once, however often sent
    assert log.count("encoding 'yuv422' is not supported") == 1, log


def test_sensor_node_without_its_camera_keeps_publishing_the_line(rospy_node, nodes, wait, tmp_path):
    from std_msgs.msg import String, UInt8MultiArray
    ns = _ns()
    proc = nodes.rosrun("mailbot_perception", "sensor_node", f"__ns:={ns}", camera="v4l2",
                        device=str(tmp_path / "video7"), reopen_min=0.1, reopen_max=0.4)
    out = Recorder(rospy_node, f"{ns}/perceptions", String)
    raw = rospy_node.Publisher(f"{ns}/line_sensor/raw", UInt8MultiArray, queue_size=1)
    _connected(wait, raw)

    def line_while_retrying():
        raw.publish(UInt8MultiArray(data=bytes((0, 1, 1))))
        return len(out.msgs) >= 12 and proc.log_path.read_text().count("cannot open; retrying") >= 3
    assert wait(line_while_retrying, 30, period=0.05), (len(out.msgs), proc.log_path.read_text())
    out.close()
    nodes.stop(proc)
    assert set(out.texts()) == {"line(left)"}


def test_sensor_node_reads_a_v4l2_style_device_and_reopens_it(rospy_node, nodes, wait, tmp_path):
    from std_msgs.msg import String, UInt8MultiArray
    video = str(tmp_path / "camera.avi")  # cv2.VideoCapture opens it like a device; its end = unplugged
    writer = cv2.VideoWriter(video, cv2.VideoWriter_fourcc(*"MJPG"), 10, (320, 240))
    for i in range(5):
        writer.write(cv2.cvtColor(draw_qr_frame("post1", rotation_deg=-15 + 5 * i, seed=i), cv2.COLOR_GRAY2BGR))
    writer.release()
    ns = _ns()
    proc = nodes.rosrun("mailbot_perception", "sensor_node", f"__ns:={ns}", camera="v4l2", device=video,
                        reopen_min=0.2, reopen_max=0.2, frame_timeout=5.0)
    out = Recorder(rospy_node, f"{ns}/postPoint", String)
    raw = rospy_node.Publisher(f"{ns}/line_sensor/raw", UInt8MultiArray, queue_size=1)
    _connected(wait, raw)
    assert wait(lambda: out.msgs, 10), "no postPoint from the video device"
    assert wait(lambda: proc.log_path.read_text().count("camera " + video + ": opened") >= 2, 10)
    out.close()
    nodes.stop(proc)
    assert set(out.texts()) == {"postPoint(post1,unknown)"}


@pytest.mark.parametrize("map_file, destination, steps", [
    ("analogue.yaml", "post2", [("postPoint(post3,post4)", "left"), ("postPoint(post3,post5)", "right"),
                                ("postPoint(post2,post3)", "arrived")]),
    ("analogue.yaml", "post5", [("postPoint(post3,post4)", "forward"), ("postPoint(post4,unknown)", "forward")]),
    ("tunnels.yaml", "t21", [("postPoint(t11,t10)", "left"), ("postPoint(t10,t11)", "behind"),
                             ("postPoint(t21,t11)", "arrived")]),
    ("tunnels.yaml", "mailroom", [("postPoint(t01,t11)", "right"), ("postPoint(t00,t01)", "left"),
                                  ("postPoint(t00,t10)", "forward"), ("postPoint(mailroom,t00)", "arrived")]),
])
def test_navigator_answers_post_points_on_both_maps(rospy_node, nodes, wait, map_file, destination, steps):
    from std_msgs.msg import String
    ns = _ns()
    proc = nodes.rosrun("mailbot_perception", "navigator", f"__ns:={ns}", map=str(REPO_MAPS / map_file))
    out = Recorder(rospy_node, f"{ns}/perceptions", String)
    points = rospy_node.Publisher(f"{ns}/postPoint", String, queue_size=10)
    dest = rospy_node.Publisher(f"{ns}/setDestination", String, queue_size=10)
    _connected(wait, points, dest)
    assert wait(lambda: out.sub.get_num_connections() > 0, 10)
    _prime(points, String(steps[0][0]), out, wait)
    first = f"direction({destination},{steps[0][1]})"
    dest.publish(String(destination))

    # setDestination and postPoint are two connections: ask until the answer has the destination
    def answered_with_destination():
        points.publish(String(steps[0][0]))
        return first in out.texts()
    assert wait(answered_with_destination, 15, period=0.1), out.texts()
    texts = out.texts()
    assert set(texts[:texts.index(first)]) == {"direction(unknown,unknown)"}
    dest.publish(String("nowhere"))  # not a post: logged, the destination stays
    assert wait(lambda: "'nowhere' is not a post" in proc.log_path.read_text(), 15)
    for point, d in steps:
        n = len(out.msgs)
        points.publish(String(point))
        expected = f"direction({destination},{d})"
        assert wait(lambda: len(out.msgs) > n and out.texts()[-1] == expected, 15), out.texts()[n:]
        # before it, only answers to the repeated first point that were still on their way
        assert set(out.texts()[n:-1]) <= {first}
    out.close()
    nodes.stop(proc)


def test_a_navigator_started_again_goes_on_with_the_destination_the_killed_one_had(rospy_node, nodes, wait):
    import signal
    from std_msgs.msg import String
    ns = _ns()
    first = nodes.rosrun("mailbot_perception", "navigator", f"__ns:={ns}", map=str(REPO_MAPS / "analogue.yaml"))
    out = Recorder(rospy_node, f"{ns}/perceptions", String)
    points = rospy_node.Publisher(f"{ns}/postPoint", String, queue_size=10)
    dest = rospy_node.Publisher(f"{ns}/setDestination", String, queue_size=10)
    _connected(wait, points, dest)

    def destined():   # asked until it took it: it keeps it in ~resume
        dest.publish(String("post4"))
        return rospy_node.get_param(f"{ns}/navigator/resume", "") == "post4"
    assert wait(destined, 15, period=0.2)
    first.send_signal(signal.SIGKILL)   # as a crash: nothing of its own is cleaned up
    first.wait(10)
    again = nodes.rosrun("mailbot_perception", "navigator", f"__ns:={ns}", map=str(REPO_MAPS / "analogue.yaml"))
    assert wait(lambda: "resumed: destination post4" in again.log_path.read_text(), 20), again.log_path.read_text()
    assert not out.msgs     # no post point was sent to the first one
    # and no setDestination since: the first answer of the new navigator already goes to post4
    _prime(points, String("postPoint(post3,post2)"), out, wait)
    assert out.texts()[0] == "direction(post4,right)", out.texts()
    out.close()


def test_map_markers_draws_the_map_the_robot_and_its_route(rospy_node, nodes, wait):
    from nav_msgs.msg import Path
    from std_msgs.msg import String
    from visualization_msgs.msg import Marker, MarkerArray
    ns = _ns()
    proc = nodes.rosrun("mailbot_perception", "map_markers", f"__ns:={ns}")
    arrays = Recorder(rospy_node, f"{ns}/map_markers", MarkerArray)
    routes = Recorder(rospy_node, f"{ns}/route", Path)
    assert wait(lambda: arrays.msgs and routes.msgs, 15), "latched map not received"
    first = arrays.msgs[-1].markers
    assert first[0].action == Marker.DELETEALL
    spheres = [m for m in first if m.ns == "posts"]
    assert sorted((m.pose.position.x, m.pose.position.y) for m in spheres) == sorted(
        [(0.0, 3.0), (0.0, 1.5), (1.5, 1.5), (1.5, 0.0), (1.5, 3.0)])
    assert {m.text for m in first if m.ns == "names"} == {"post1", "post2", "post3", "post4", "post5"}
    assert all(m.header.frame_id == "map" for m in first)
    assert routes.msgs[-1].poses == []
    points = rospy_node.Publisher(f"{ns}/postPoint", String, queue_size=10)
    dest = rospy_node.Publisher(f"{ns}/setDestination", String, queue_size=10)
    _connected(wait, points, dest)
    dest.publish(String("post1"))
    points.publish(String("postPoint(post4,unknown)"))
    assert wait(lambda: routes.msgs[-1].poses, 5)
    route = [(p.pose.position.x, p.pose.position.y) for p in routes.msgs[-1].poses]
    assert route == [(1.5, 0.0), (1.5, 1.5), (0.0, 1.5), (0.0, 3.0)]  # post4 -> post3 -> post2 -> post1
    last = arrays.msgs[-1].markers
    (current,) = [m for m in last if m.ns == "current"]
    (destination,) = [m for m in last if m.ns == "destination"]
    assert (current.pose.position.x, current.pose.position.y) == (1.5, 0.0)
    assert (destination.pose.position.x, destination.pose.position.y) == (0.0, 3.0)
    # what names no post of the map is refused, logged, and changes nothing drawn
    published = len(arrays.msgs)
    dest.publish(String("post9"))
    dest.publish(String("Post1"))
    points.publish(String("postPoint(post7,post4)"))
    points.publish(String("postPoint(X,post4)"))
    warnings = ["setDestination: 'post9' is not a post of map 'analogue'; not shown",
                "setDestination: ", "postPoint: 'post7' is not a post of map 'analogue'", "postPoint: "]
    assert wait(lambda: sum(w in proc.log_path.read_text() for w in warnings) == 4
                and proc.log_path.read_text().count("setDestination: ") >= 2
                and proc.log_path.read_text().count("postPoint: ") >= 2, 10), proc.log_path.read_text()
    dest.publish(String("post2"))          # then a good one is drawn again
    assert wait(lambda: len(arrays.msgs) > published, 5)
    assert len(arrays.msgs) == published + 1
    (destination,) = [m for m in arrays.msgs[-1].markers if m.ns == "destination"]
    assert (destination.pose.position.x, destination.pose.position.y) == (0.0, 1.5)
    arrays.close()
    routes.close()


@pytest.mark.parametrize("params, message", [
    ({"line_backend": "gpio"}, "needs the RPi.GPIO library"),
    ({"map": "__BROKEN__"}, "broken.yaml:4: edge #1: unknown post 'b'"),
])
def test_sensor_node_refuses_to_start_with_a_clear_reason(rospy_node, nodes, tmp_path, params, message):
    if params.get("map") == "__BROKEN__":
        broken = tmp_path / "broken.yaml"
        broken.write_text("posts:\n  - {name: a, x: 0, y: 0}\nedges:\n  - {from: a, to: b}\n")
        params = {"map": str(broken)}
    proc = nodes.rosrun("mailbot_perception", "sensor_node", f"__ns:={_ns()}", **params)
    assert proc.wait(20) == 1
    assert message in proc.log_path.read_text()
