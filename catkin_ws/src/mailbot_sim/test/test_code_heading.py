"""Which way the robot faces on a post, read from the post's QR code in real rendered, decoded frames."""
import math

import pytest

from mailbot_perception.code_heading import parse_facing, robot_yaw
from mailbot_perception.maps import default_map_path, load_map
from mailbot_perception.navigation import Navigator
from mailbot_perception.qr_camera import make_decoder
from mailbot_perception.sensor_core import SensorCore
from mailbot_sim.camera import CameraRenderer
from mailbot_sim.kinematics import Pose


def _off_deg(a: float, b: float) -> float:
    return abs(math.degrees(math.atan2(math.sin(a - b), math.cos(a - b))))


@pytest.mark.parametrize("decoder", ["zxing", "opencv"])
def test_the_codes_corners_give_the_robots_yaw_within_ten_degrees(decoder):
    analogue = load_map(default_map_path())
    post = analogue.post("post3")
    renderer = CameraRenderer()
    dec = make_decoder(decoder)
    read = 0
    for deg in range(-180, 180, 15):
        for along in (-0.03, 0.0, 0.03):        # where the robot stops on the post varies
            yaw = math.radians(deg)
            pose = Pose(post.x + along * math.cos(yaw), post.y + along * math.sin(yaw), yaw)
            decoded = dec.decode(renderer.render(pose, post).copy())
            if decoded.text is None:
                continue
            read += 1
            assert decoded.text == "post3" and len(decoded.corners) == 4
            assert _off_deg(robot_yaw(decoded.corners), yaw) < 10.0, (deg, along)
    assert read >= 48, read     # of 72 poses: most frames of a robot on its post are read


def test_the_first_post_comes_with_facing_and_the_navigator_turns_the_right_way():
    analogue = load_map(default_map_path())
    renderer = CameraRenderer()
    core = SensorCore(analogue, make_decoder("zxing"))
    post = analogue.post("post3")
    frame = renderer.render(Pose(post.x, post.y, math.pi), post).copy()   # facing west, to post2
    core.on_raw((1, 0, 1), 0.0)
    core.on_frame(lambda: frame, 0.0)
    out = core.tick(0.05)
    assert out.post_point == "postPoint(post3,unknown)"
    where, yaw = parse_facing(out.facing)
    assert where == "post3" and _off_deg(yaw, math.pi) < 10.0
    assert "facing" not in out.perceptions            # the agent's perceptions stay the paper's
    nav = Navigator(analogue)
    nav.set_destination("post4")                      # south of post3
    assert nav.on_post_point(out.post_point).direction == "forward"    # blind: as the paper's navigator
    nav.on_facing(out.facing)
    assert nav.on_post_point(out.post_point).direction == "left"
    nav.set_destination("post5")                      # north
    assert nav.on_post_point(out.post_point).direction == "right"
    nav.set_destination("post2")
    assert nav.on_post_point(out.post_point).direction == "forward"


def test_facing_is_said_only_while_the_previous_post_is_unknown():
    analogue = load_map(default_map_path())
    renderer = CameraRenderer()
    core = SensorCore(analogue, make_decoder("zxing"))
    t = 0.0
    for name in ("post2", "post3"):
        post = analogue.post(name)
        frame = renderer.render(Pose(post.x, post.y, 0.0), post).copy()
        core.on_frame(lambda: frame, t)
        out = core.tick(t + 0.05)
        t += 1.0
    assert out.post_point == "postPoint(post3,post2)" and out.facing is None


def test_a_robot_standing_on_its_post_keeps_reading_the_code():
    # a trial's robot at rest on post4 (its frames: this pose, this floor): zxing-cpp's binarizer
    # read none of them, the robot lost its post point and crept off the tape's end
    analogue = load_map(default_map_path())
    post = analogue.post("post4")
    renderer = CameraRenderer(seed=10)
    dec = make_decoder("zxing")
    arriving = Pose(1.4932, 0.0232, -1.5403)
    standing = Pose(1.4931630779637808, 0.0031878160734004637, -1.5402675029923194)
    assert dec.decode(renderer.render(arriving, post).copy()).text == "post4"
    texts = [dec.decode(renderer.render(standing, post).copy()).text for _ in range(8)]
    assert texts == ["post4"] * 8
