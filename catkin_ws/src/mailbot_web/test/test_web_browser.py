"""The web server node on a real master with the dispatcher and one simulated robot (/mailbot1),
driven in Debian's chromium by Playwright: staff request post1 -> post4 on the map, watch the robot
move and are told it is delivered; another staff user neither sees it nor may cancel it; an
operator sees the robots and a mind. Screenshots of the desktop and phone layouts are kept in
runs/test-output/mailbot_web/ and checked for the map's posts and the robot."""
import os
import shutil
import signal
import socket
import time
import urllib.request
from pathlib import Path

import pytest

from mailbot_sim.processes import wait_for
from mailbot_testing.leftovers import marked_env, marked_processes
from mailbot_testing.ros_graph import NodeLauncher, RosMaster
from mailbot_web.users import Role, UserStore

pytestmark = pytest.mark.timeout(900)
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
OUT = Path(__file__).resolve().parents[4] / "runs" / "test-output" / "mailbot_web"
PASSWORD = "correct horse"
DESKTOP = {"width": 1280, "height": 900}
PHONE = {"width": 390, "height": 844}
ROBOT_RGB = (0xd6, 0x33, 0x6c)    # style.css: svg.map g.robot circle
POST_RGB = (0x24, 0x34, 0x47)     # style.css: svg.map g.post circle
TAPE_RGB = (0xe1, 0xb1, 0x2c)

LAUNCH = """<launch>
  <group ns="mailbot1">
    <include file="$(find mailbot_agent)/launch/sim.launch">
      <arg name="agent_name" value="mailbot1"/>
      <arg name="start" value="post4"/>
      <arg name="battery" value="0.95"/>
      <arg name="rate_factor" value="3"/>
      <arg name="floor_texture" value="false"/>
    </include>
  </group>
  <include file="$(find mailbot_service)/launch/dispatcher.launch">
    <arg name="db" value="{db}"/>
    <arg name="robots" value="[mailbot1, mailbot2]"/>
  </include>
  <include file="$(find mailbot_web)/launch/web.launch">
    <arg name="port" value="{port}"/>
    <arg name="base_frames" value="{{mailbot1: base_footprint}}"/>
  </include>
</launch>
"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def graph(tmp_path):
    env, mark = marked_env()
    saved = dict(os.environ)
    os.environ.update(env)
    master = RosMaster(tmp_path)
    launcher = NodeLauncher(master, tmp_path)
    try:
        yield launcher
    finally:
        launcher.stop_all()
        master.stop()
        for p in marked_processes(mark):
            try:
                os.kill(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        os.environ.clear()
        os.environ.update(saved)


@pytest.fixture
def browser():
    from playwright.sync_api import sync_playwright
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox", "--disable-gpu"])
        try:
            yield b
        finally:
            b.close()


def up(url: str) -> bool:
    try:
        with urllib.request.urlopen(url + "/login", timeout=2) as r:
            return r.status == 200
    except OSError:
        return False


RECORD_NOTIFICATIONS = """
window.shownNotifications = [];
class RecordedNotification {
  constructor(title, opts) { window.shownNotifications.push(title + ": " + ((opts && opts.body) || "")); }
  static get permission() { return "granted"; }
  static requestPermission() { return Promise.resolve("granted"); }
}
window.Notification = RecordedNotification;
"""


def log_in(browser, url, name, viewport=DESKTOP):
    context = browser.new_context(viewport=viewport)
    # events, not time, decide these tests: Playwright's 30 s default is too short on 2 loaded cores
    context.set_default_timeout(120_000)
    context.add_init_script(RECORD_NOTIFICATIONS)
    page = context.new_page()
    page.goto(url + "/")
    assert page.url.endswith("/login")
    page.fill("input[name=name]", name)
    page.fill("input[name=password]", PASSWORD)
    page.click("button[type=submit]")
    page.wait_for_url(url + "/")
    page.wait_for_selector("body[data-live=yes]")
    return page


def colour_pixels(path: Path, rgb, tol=12) -> int:
    import numpy as np
    from PIL import Image
    img = np.asarray(Image.open(path).convert("RGB")).astype(int)
    return int((np.abs(img - np.array(rgb)).max(axis=2) <= tol).sum())


def until(page, js: str, timeout_s: float) -> None:
    """Wait until the page's expression is true (polled from here: the page's CSP forbids the eval
    that Playwright's wait_for_function needs)."""
    deadline = time.monotonic() + timeout_s
    while not page.evaluate(js):
        assert time.monotonic() < deadline, f"not within {timeout_s} s: {js}"
        page.wait_for_timeout(250)


def screenshot(page, name) -> Path:
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / name
    page.screenshot(path=str(path), full_page=True)
    return path


def check_map_shot(path: Path, page) -> None:
    """The posts, the tape and the robot are drawn, and the map fits the viewport's width."""
    assert colour_pixels(path, ROBOT_RGB) > 30, f"{path}: no robot drawn"
    assert colour_pixels(path, POST_RGB) > 5 * 20, f"{path}: fewer posts than the map's 5"
    assert colour_pixels(path, TAPE_RGB) > 200, f"{path}: no tape drawn"
    box = page.locator("#map").bounding_box()
    assert box["x"] >= 0 and box["x"] + box["width"] <= page.viewport_size["width"] + 1, box
    assert page.locator("#map g.post").count() == 5
    assert page.evaluate("document.documentElement.scrollWidth") <= page.viewport_size["width"] + 1


def test_staff_request_watch_and_are_told_operators_see_robots_and_minds(graph, tmp_path, browser):
    db, port = tmp_path / "requests.db", free_port()
    url = f"http://127.0.0.1:{port}"
    users = UserStore(tmp_path / "users.db")   # beside the dispatcher's store: the server's default
    for name, role in (("alice", Role.STAFF), ("bob", Role.STAFF), ("olga", Role.OPERATOR)):
        users.add_user(name, role, PASSWORD)
    users.close()
    launch = tmp_path / "fleet.launch"
    launch.write_text(LAUNCH.format(db=db, port=port))
    fleet = graph.run("roslaunch", str(launch), name="fleet")
    assert wait_for(lambda: up(url), 120), fleet.log_path.read_text()[-3000:]

    alice = log_in(browser, url, "alice")
    # the pick-up and the delivery chosen on the map
    alice.click('#map g.post[data-post="post1"]')
    alice.click('#map g.post[data-post="post4"]')
    assert (alice.input_value("#sender"), alice.input_value("#receiver")) == ("post1", "post4")
    alice.fill("#note", "<script>window.pwned=1</script>'; DROP TABLE users; --")
    alice.click("#request-form button[type=submit]")
    alice.wait_for_selector('#requests tr[data-request="1"]')
    row = alice.locator('#requests tr[data-request="1"]')
    assert "<script>window.pwned=1</script>" in row.inner_text()   # shown as text
    assert alice.evaluate("window.pwned") is None                  # not run

    # the robot on the map, moving
    alice.wait_for_selector('#map g.robot[data-robot="mailbot1"]', timeout=120_000)
    robot = alice.locator('#map g.robot[data-robot="mailbot1"]')
    positions = set()
    deadline = time.monotonic() + 240
    while len(positions) < 5 and time.monotonic() < deadline:
        positions.add(robot.get_attribute("transform"))
        alice.wait_for_timeout(500)
    assert len(positions) >= 5, positions
    check_map_shot(screenshot(alice, "staff-desktop.png"), alice)
    phone = log_in(browser, url, "alice", PHONE)
    phone.wait_for_selector('#map g.robot[data-robot="mailbot1"]', timeout=60_000)
    check_map_shot(screenshot(phone, "staff-phone.png"), phone)

    # another staff user: does not see it, may not cancel it
    bob = log_in(browser, url, "bob")
    assert bob.locator('#requests tr[data-request="1"]').count() == 0
    assert bob.evaluate("fetch('/api/requests').then(r => r.json()).then(l => l.length)") == 0
    status = bob.evaluate("""fetch('/api/requests/1/cancel', {method: 'POST',
        headers: {'X-CSRF-Token': document.getElementById('who').dataset.csrf}}).then(r => r.status)""")
    assert status == 403

    # an operator: every robot of the fleet, the request on its robot, a mind
    olga = log_in(browser, url, "olga")
    olga.wait_for_selector('#robots tr[data-robot="mailbot2"]')
    assert olga.locator("#robots tbody tr").count() == 2
    assert olga.locator('#map g.robot[data-robot="mailbot1"]').count() == 1
    assert olga.locator('#map g.robot[data-robot="mailbot2"]').count() == 0   # no graph, no pose: not drawn
    until(olga, "document.querySelector('#robots tr[data-robot=mailbot1]').innerText.includes('#1 post1')", 60)
    olga.select_option("#mind-robot", "mailbot1")
    until(olga, "document.getElementById('mind').textContent.includes('beliefs (')", 60)
    assert "agent mailbot1" in olga.inner_text("#mind")
    check_map_shot(screenshot(olga, "operator-desktop.png"), olga)

    # delivered: on the page and by a notification, within the mission's time
    until(alice, "window.mailbotNotices.some(n => n.endsWith(': delivered'))", 400)
    assert "delivered" in row.inner_text()
    shown = alice.evaluate("window.shownNotifications")
    assert any("picked up by mailbot1" in n for n in shown) and any(n.endswith(": delivered") for n in shown), shown
    assert bob.evaluate("window.mailbotNotices.length") == 0
    screenshot(alice, "staff-delivered.png")
    # the API's own page, from this server only
    olga.goto(url + "/docs")
    olga.wait_for_selector("#endpoints tbody tr")
    assert "/api/requests/{rid}/cancel" in olga.inner_text("#endpoints")


def test_sigint_stops_the_server_with_a_live_stream_open_and_a_taken_port_is_refused(graph, tmp_path):
    import re

    import httpx
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    users = UserStore(tmp_path / "users.db")
    users.add_user("alice", Role.STAFF, PASSWORD)
    users.close()
    server = graph.rosrun("mailbot_web", "server", port=port, users_db=str(tmp_path / "users.db"))
    assert wait_for(lambda: up(url), 60), server.log_path.read_text()
    second = graph.run("rosrun", "mailbot_web", "server", "__name:=web2", f"_port:={port}",
                       f"_users_db:={tmp_path / 'users2.db'}", name="web2")
    assert second.wait(timeout=60) == 1
    assert f"cannot listen on 127.0.0.1:{port} (~host, ~port)" in second.log_path.read_text()
    bad = graph.run("rosrun", "mailbot_web", "server", "__name:=web3", f"_port:={free_port()}", "_rate_limit:=five",
                    f"_users_db:={tmp_path / 'users3.db'}", name="web3")
    assert bad.wait(timeout=60) == 1
    assert "rate limit must be COUNT/SECONDS (e.g. 10/60), not 'five'" in bad.log_path.read_text()
    with httpx.Client(base_url=url, timeout=10) as client:
        csrf = re.search(r'name="csrf" value="([^"]+)"', client.get("/login").text).group(1)
        assert client.post("/login", data={"name": "alice", "password": PASSWORD, "csrf": csrf}).status_code == 303
        with client.stream("GET", "/api/events") as events:
            first = next(events.iter_text())
            assert "event: hello" in first
            server.send_signal(signal.SIGINT)
            assert server.wait(timeout=20) == 0
    assert "server: stopped by SIGINT" in server.log_path.read_text()
    assert not up(url)
