"""Integration: rviz with launch/mailbot.rviz under Xvfb really draws the map, the robot and the route.

A real Xvfb, map_markers on maps/analogue.yaml, a static tf map -> base_footprint and rviz started by
launch/rviz.launch; the checks read the pixels of screenshots (the marker colours come from
mailbot_perception.markers, so the test follows the code). The PNGs are kept in the test's tmp_path
and copied to $ROS_HOME/test_output/ (git-ignored) for a person to look at.
"""
from __future__ import annotations

import math
import os
import select
import shutil
import signal
import subprocess
import time
from pathlib import Path
from typing import Dict, Iterator, List, Optional, Tuple

import cv2
import numpy as np
import pytest
from PIL import Image

from mailbot_perception import markers
from mailbot_perception.maps import load_map

REPO = Path(__file__).resolve().parents[1]
MAP = REPO / "maps" / "analogue.yaml"
RENDER_DEADLINE = 40.0
# The robot stands half way along post2 -> post3, facing map +y (up on the screen).
ROBOT_XY, ROBOT_YAW = (0.75, 1.5), math.pi / 2
AXES_LENGTH = 0.35  # launch/mailbot.rviz, display "Robot"
ROUTE_RGB = (1.0, 0.0, 1.0)  # launch/mailbot.rviz, display "Route"
AXIS_X_RGB = (1.0, 0.0, 0.0)  # rviz draws an Axes display's x in pure red

Pixel = Tuple[float, float]


class Xvfb:
    """A virtual X server on a display number it picks itself (-displayfd), so no clash is possible."""

    def __init__(self, log_path: Path, timeout: float = 10.0) -> None:
        read_fd, write_fd = os.pipe()
        self._log = open(log_path, "wb")
        try:
            self.proc = subprocess.Popen(
                ["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "1280x800x24", "-nolisten", "tcp"],
                pass_fds=(write_fd,), stdout=self._log, stderr=subprocess.STDOUT, start_new_session=True)
        finally:
            os.close(write_fd)
        # Xvfb writes the number and the newline separately and dies if the pipe is gone in between.
        got, end = b"", time.monotonic() + timeout
        try:
            while not got.endswith(b"\n") and time.monotonic() < end:
                ready, _, _ = select.select([read_fd], [], [], max(end - time.monotonic(), 0))
                chunk = os.read(read_fd, 16) if ready else b""
                if ready and not chunk:
                    break
                got += chunk
        finally:
            os.close(read_fd)
        number = got.decode().strip()
        if not number.isdigit():
            self.stop()
            raise RuntimeError(f"Xvfb did not report a display within {timeout} s; see {log_path}")
        self.display = f":{number}"

    def screenshot(self, path: Path, attempts: int = 5) -> np.ndarray:
        """The whole screen as an RGB array, also written to path.

        import can fail while a window is being mapped (rviz's start), so it is retried.
        """
        for _ in range(attempts):
            done = subprocess.run(["import", "-display", self.display, "-window", "root", str(path)],
                                  capture_output=True, text=True, timeout=15)
            if done.returncode == 0:
                return np.asarray(Image.open(path).convert("RGB"))
            time.sleep(0.2)
        raise RuntimeError(f"import failed {attempts} times on {self.display}: {done.stderr.strip()}")

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._log.close()


@pytest.fixture
def xvfb(tmp_path: Path) -> Iterator[Xvfb]:
    server = Xvfb(tmp_path / "xvfb.log")
    try:
        yield server
    finally:
        server.stop()


def colour_mask(rgb: np.ndarray, colour, tol: float = 0.08, min_level: int = 60) -> np.ndarray:
    """Pixels of the colour's hue whatever the lighting: same channel ratios to the brightest channel.

    rviz shades spheres and cubes, so a marker's pixels are its colour scaled; anti-aliased edges
    (blends with the background or white text) change the ratios and drop out.
    """
    target = np.array(colour[:3], float)
    target /= target.max()
    px = rgb.astype(float)
    level = px.max(axis=2)
    ratio = px / np.maximum(level, 1.0)[..., None]
    return (level >= min_level) & (np.abs(ratio - target).max(axis=2) <= tol)


def blobs(mask: np.ndarray, min_area: int = 30) -> List[Pixel]:
    """Centroids (x, y) of the mask's connected parts; the names' text splits a sphere, so close gaps."""
    closed = cv2.dilate(mask.astype(np.uint8), np.ones((5, 5), np.uint8), iterations=2)
    count, labels, stats, centroids = cv2.connectedComponentsWithStats(closed, connectivity=8)
    found = []
    for i in range(1, count):
        area = int(mask[labels == i].sum())  # the colour's own pixels, not the dilation's
        if area >= min_area:
            found.append((float(centroids[i][0]), float(centroids[i][1])))
    return found


class ScreenFit:
    """Map metres -> screen pixels (top-down view: x right, y up), fitted on the posts' blobs."""

    def __init__(self, posts: Dict[str, Pixel], centroids: List[Pixel]) -> None:
        names = list(posts)
        world = np.array([posts[n] for n in names])
        screen = np.array(centroids)
        # Normalise both point sets (centre, spread; y flipped) and match each post to its nearest blob.
        w = (world - world.mean(0)) * (1, -1)
        w /= np.sqrt((w ** 2).sum(1).mean())
        s = screen - screen.mean(0)
        s /= np.sqrt((s ** 2).sum(1).mean())
        distance = np.linalg.norm(w[:, None, :] - s[None, :, :], axis=2)
        nearest = distance.argmin(1)
        self.layout_error = float(distance[np.arange(len(names)), nearest].max())
        self.one_to_one = len(set(nearest.tolist())) == len(names)
        self.pixel_of = {n: tuple(screen[j]) for n, j in zip(names, nearest)}
        # Least squares px = a*x + bx, py = -a*y + by over the matched pairs.
        matched = screen[nearest]
        a_rows = np.concatenate([np.c_[world[:, 0], np.ones(len(names)), np.zeros(len(names))],
                                 np.c_[-world[:, 1], np.zeros(len(names)), np.ones(len(names))]])
        (self.scale, self.bx, self.by), *_ = np.linalg.lstsq(
            a_rows, np.concatenate([matched[:, 0], matched[:, 1]]), rcond=None)

    def __call__(self, x: float, y: float) -> Pixel:
        return self.scale * x + self.bx, -self.scale * y + self.by


def near(mask: np.ndarray, p: Pixel, radius: int = 4) -> int:
    x, y = int(round(p[0])), int(round(p[1]))
    return int(mask[max(y - radius, 0):y + radius + 1, max(x - radius, 0):x + radius + 1].sum())


def poll_screen(xvfb: Xvfb, path: Path, ready, rviz, deadline: float) -> np.ndarray:
    """Screenshots until ready(rgb) holds; the last one is kept at path either way."""
    end = time.monotonic() + deadline
    while True:
        rgb = xvfb.screenshot(path)
        if ready(rgb) or time.monotonic() > end or rviz.poll() is not None:
            return rgb
        time.sleep(0.5)


def keep(path: Path) -> Path:
    out = Path(os.environ.get("ROS_HOME", REPO / ".ros_home")) / "test_output"
    out.mkdir(parents=True, exist_ok=True)
    shutil.copy(path, out / path.name)
    return out / path.name


def tail(path: Path, lines: int = 15) -> str:
    return "\n".join(path.read_text(errors="replace").splitlines()[-lines:])


def test_rviz_draws_the_posts_dock_robot_and_route_where_the_map_has_them(
        rospy_node, nodes, xvfb, tmp_path):
    rospy = rospy_node
    from std_msgs.msg import String

    world = load_map(str(MAP))
    posts = {name: post.xy for name, post in world.posts.items()}
    assert len(posts) >= 5 and world.docks, "the analogue map is expected to have 5 posts and a dock"

    nodes.rosrun("mailbot_perception", "map_markers", map=str(MAP))
    x, y = ROBOT_XY
    nodes.run("rosrun", "tf2_ros", "static_transform_publisher", str(x), str(y), "0", str(ROBOT_YAW),
              "0", "0", "map", "base_footprint", name="static_tf")
    rviz = nodes.run("roslaunch", str(REPO / "launch" / "rviz.launch"), name="rviz",
                     env={"DISPLAY": xvfb.display})

    # 1. The plain map: every post a blob of the post colour, laid out as on the map; the dock; the robot.
    view = tmp_path / "rviz_view.png"

    def robot_at_its_pose(rgb):
        # rviz may draw the Axes before base_footprint's tf has come (a loaded CI run shot them 1.8 m
        # off, at the map's origin): the shot to check is one with the robot where tf puts it
        found = blobs(colour_mask(rgb, markers.POST))
        if len(found) != len(posts):
            return False
        at = ScreenFit(posts, found)
        want = at(x + AXES_LENGTH / 2 * math.cos(ROBOT_YAW), y + AXES_LENGTH / 2 * math.sin(ROBOT_YAW))
        red = blobs(colour_mask(rgb, AXIS_X_RGB, min_level=120), min_area=10)
        return any(math.dist(r, want) < 0.05 * at.scale for r in red)

    def map_drawn(rgb):
        return (len(blobs(colour_mask(rgb, markers.POST))) >= len(posts)
                and colour_mask(rgb, markers.DOCK).sum() > 0 and colour_mask(rgb, AXIS_X_RGB).sum() > 0
                and robot_at_its_pose(rgb))

    rgb = poll_screen(xvfb, view, map_drawn, rviz, RENDER_DEADLINE)
    kept = keep(view)
    assert rviz.poll() is None, f"rviz exited with {rviz.returncode}:\n{tail(rviz.log_path)}"
    post_blobs = blobs(colour_mask(rgb, markers.POST))
    assert len(post_blobs) == len(posts), (
        f"{len(post_blobs)} post-coloured blobs, want {len(posts)} (one per post); see {kept}\n"
        f"{tail(rviz.log_path)}")
    fit = ScreenFit(posts, post_blobs)
    assert fit.one_to_one and fit.layout_error < 0.1, (
        f"the post blobs are not laid out like the map (error {fit.layout_error:.2f}); see {kept}")
    assert fit.scale > 20, f"{fit.scale:.1f} px/m: the map is drawn too small to see; see {kept}"
    px = fit.pixel_of
    assert px["post1"][1] < px["post2"][1] and px["post3"][0] > px["post2"][0], f"see {kept}"
    assert px["post4"][1] > px["post3"][1] and px["post5"][1] < px["post3"][1], f"see {kept}"

    dock = world.docks[0]
    dock_blobs = blobs(colour_mask(rgb, markers.DOCK))
    assert len(dock_blobs) == len(world.docks), f"dock blobs {dock_blobs}; see {kept}"
    dx, dy = np.subtract(dock_blobs[0], fit(*posts[dock]))
    assert math.hypot(dx, dy) < 0.05 * fit.scale, f"the dock is not drawn on {dock}; see {kept}"

    edge_mask = colour_mask(rgb, markers.EDGE)
    for edge in world.edges:
        (ax, ay), (bx, by) = edge.tape[0], edge.tape[1]
        quarter = fit(ax + (bx - ax) / 4, ay + (by - ay) / 4)
        assert near(edge_mask, quarter), f"no tape drawn on {edge.a}-{edge.b}; see {kept}"

    # The robot's x axis (its heading) starts at its pose and points along its yaw.
    red = blobs(colour_mask(rgb, AXIS_X_RGB, min_level=120), min_area=10)
    half = AXES_LENGTH / 2
    want = fit(x + half * math.cos(ROBOT_YAW), y + half * math.sin(ROBOT_YAW))
    assert red, f"the robot's pose (red x axis) is not drawn; see {kept}"
    closest = min(math.dist(r, want) for r in red)
    assert closest < 0.05 * fit.scale, (
        f"the robot's heading is drawn {closest:.0f} px from where its pose puts it; see {kept}")

    # 2. A current post and a destination: the route appears along the tape, only on the route's edges.
    pub_post = rospy.Publisher("postPoint", String, queue_size=1, latch=True)
    pub_dest = rospy.Publisher("setDestination", String, queue_size=1, latch=True)
    pub_post.publish(String("postPoint(post1,post2)"))
    pub_dest.publish(String("post4"))
    route_png = tmp_path / "rviz_route.png"
    on_route = [("post1", "post2"), ("post2", "post3"), ("post3", "post4")]

    def quarter_of(a: str, b: str) -> Pixel:
        (ax, ay), (bx, by) = posts[a], posts[b]
        return fit(ax + (bx - ax) / 4, ay + (by - ay) / 4)

    def route_drawn(rgb):
        mask = colour_mask(rgb, ROUTE_RGB)
        return all(near(mask, quarter_of(a, b)) for a, b in on_route)

    rgb = poll_screen(xvfb, route_png, route_drawn, rviz, RENDER_DEADLINE / 2)
    kept_route = keep(route_png)
    route_mask = colour_mask(rgb, ROUTE_RGB)
    for a, b in on_route:
        assert near(route_mask, quarter_of(a, b)), f"no route drawn on {a}-{b}; see {kept_route}"
    assert not near(route_mask, quarter_of("post3", "post5")), f"route drawn off the route; see {kept_route}"
    # The destination is ringed in its colour (a translucent sphere wider than the post's).
    ring = fit.scale * markers_ring_radius()
    dest = fit(*posts["post4"])
    ring_points = [(dest[0] + ring * math.cos(t), dest[1] + ring * math.sin(t))
                   for t in np.linspace(0, 2 * math.pi, 16, endpoint=False)]
    reddish = [rgb[int(round(q[1])), int(round(q[0]))].astype(int) for q in ring_points]
    assert sum(int(p[0]) > 2 * int(p[1]) and int(p[0]) > 2 * int(p[2]) for p in reddish) >= 12, (
        f"the destination post4 is not highlighted; see {kept_route}")


def markers_ring_radius(post_size: float = 0.2) -> float:
    """Half way between the post's sphere and the wider highlight sphere around it (markers.py)."""
    post = [s for s in markers.map_markers(load_map(str(MAP)), None, "post4", post_size)
            if s.ns == "destination"][0]
    return (post.scale[0] / 2 + post_size / 2) / 2
