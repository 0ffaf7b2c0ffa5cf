"""The web server node on a real master with the dispatcher and one simulated robot (/mailbot1),
driven in Debian's chromium by Playwright: staff request post1 -> post4 on the map, watch the robot
move and are told it is delivered; another staff user neither sees it nor may cancel it; an
operator sees the robots and a mind. Then on a real two-robot fleet (launch/fleet_sim.launch
robots:=2): an operator sees both robots move on the map (pose events counted per robot, their rate
on the poses' own stamps), their battery, state, request and a mind. Screenshots of the desktop and phone layouts are kept in
runs/test-output/mailbot_web/ and checked for the map's posts and the robot."""
import shutil
import signal
import time
import urllib.request
from pathlib import Path

import pytest

from mailbot_sim.processes import wait_for
from mailbot_sim.processes import free_port
from mailbot_testing.ros_graph import one_robot_launch, own_graph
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

WEB_LAUNCH = """
  <include file="$(find mailbot_web)/launch/web.launch">
    <arg name="port" value="{port}"/>
    <arg name="base_frames" value="{{mailbot1: base_footprint}}"/>
  </include>"""


@pytest.fixture
def graph(tmp_path):
    with own_graph(tmp_path) as launcher:
        yield launcher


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
    return log_in_context(browser.new_context(viewport=viewport), url, name)


def log_in_context(context, url, name):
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


def colour_pixels(path: Path, rgb, tol=12, box=None) -> int:
    """Pixels of that colour on the shot, or inside a box of it (a bounding_box: the page is not scrolled)."""
    import numpy as np
    from PIL import Image
    img = np.asarray(Image.open(path).convert("RGB")).astype(int)
    if box is not None:
        x0, y0 = max(0, int(box["x"]) - 1), max(0, int(box["y"]) - 1)
        img = img[y0:int(box["y"] + box["height"]) + 2, x0:int(box["x"] + box["width"]) + 2]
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


def glyph_box(page, name: str) -> dict:
    return page.locator(f'#map g.robot[data-robot="{name}"] circle').bounding_box()


def union(a: dict, b: dict) -> dict:
    x, y = min(a["x"], b["x"]), min(a["y"], b["y"])
    return {"x": x, "y": y, "width": max(a["x"] + a["width"], b["x"] + b["width"]) - x,
            "height": max(a["y"] + a["height"], b["y"] + b["height"]) - y}


def fleet_shot(page, name: str, robots) -> Path:
    """A screenshot, checked for each robot at its glyph's place: the robots move while it is taken,
    so inside the union of their boxes before and after it."""
    before = {r: glyph_box(page, r) for r in robots}
    path = screenshot(page, name)
    for r in robots:
        box = union(before[r], glyph_box(page, r))
        assert colour_pixels(path, ROBOT_RGB, box=box) >= 10, f"{path}: {r} not drawn at its place {box}"
    return path


def check_map_shot(path: Path, page, posts: int = 5, post_px: int = 20) -> None:
    """The posts, the tape and the robot are drawn, and the map fits the viewport's width."""
    assert colour_pixels(path, ROBOT_RGB) > 30, f"{path}: no robot drawn"
    box = page.locator("#map").bounding_box()
    # in the map only: the header's colour is the posts'
    assert colour_pixels(path, POST_RGB, box=box) > posts * post_px, f"{path}: fewer posts drawn than the map's {posts}"
    assert colour_pixels(path, TAPE_RGB, box=box) > 200, f"{path}: no tape drawn"
    assert box["x"] >= 0 and box["x"] + box["width"] <= page.viewport_size["width"] + 1, box
    assert page.locator("#map g.post").count() == posts
    assert page.evaluate("document.documentElement.scrollWidth") <= page.viewport_size["width"] + 1


def test_staff_request_watch_and_are_told_operators_see_robots_and_minds(graph, tmp_path, browser):
    db, port = tmp_path / "requests.db", free_port()
    url = f"http://127.0.0.1:{port}"
    users = UserStore(tmp_path / "users.db")   # beside the dispatcher's store: the server's default
    for name, role in (("alice", Role.STAFF), ("bob", Role.STAFF), ("olga", Role.OPERATOR)):
        users.add_user(name, role, PASSWORD)
    users.close()
    launch = tmp_path / "fleet.launch"
    launch.write_text(one_robot_launch(dispatcher={"db": db, "robots": "[mailbot1, mailbot2]"},
                                        extra=WEB_LAUNCH.format(port=port)))
    fleet = graph.run("roslaunch", str(launch), name="fleet")
    assert wait_for(lambda: up(url), 120), fleet.log_path.read_text()[-3000:]

    alice = log_in(browser, url, "alice")
    # the operator's page is open before the request: a short mission may be over before it would load
    olga = log_in(browser, url, "olga")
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
    positions, on_robot = set(), set()
    olga_row = olga.locator('#robots tr[data-robot="mailbot1"]')
    deadline = time.monotonic() + 240
    while len(positions) < 5 and time.monotonic() < deadline:
        positions.add(robot.get_attribute("transform"))
        if olga_row.count():
            on_robot.add(olga_row.inner_text())    # the operator sees the request on its robot
        alice.wait_for_timeout(500)
    assert len(positions) >= 5, positions
    assert any("#1 post1" in text for text in on_robot), on_robot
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
    olga.wait_for_selector('#robots tr[data-robot="mailbot2"]')
    assert olga.locator("#robots tbody tr").count() == 2
    assert olga.locator('#map g.robot[data-robot="mailbot1"]').count() == 1
    assert olga.locator('#map g.robot[data-robot="mailbot2"]').count() == 0   # no graph, no pose: not drawn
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


FLEET_LAUNCH = """<launch>
  <include file="{repo}/launch/fleet_sim.launch">
    <arg name="robots" value="2"/>
    <arg name="floor_texture" value="false"/>
    <arg name="db" value="{db}"/>
  </include>
  <include file="$(find mailbot_web)/launch/web.launch">
    <arg name="port" value="{port}"/>
  </include>
</launch>
"""

# every robots event the page gets, per robot: [pose stamp, x, y, battery, state]
RECORD_POSES = """
window.poseEvents = {};
const RealEventSource = window.EventSource;
window.EventSource = class extends RealEventSource {
  constructor(url, opts) {
    super(url, opts);
    this.addEventListener("robots", (e) => {
      for (const r of JSON.parse(e.data)) {
        if (r.x === null) continue;
        (window.poseEvents[r.name] = window.poseEvents[r.name] || []).push([r.stamp, r.x, r.y, r.battery, r.state]);
      }
    });
  }
};
"""
POSE_EVENTS = 40
FLEET = ("mailbot1", "mailbot2")
FLEET_POST_PX = 4      # the tunnels' 39 posts are drawn smaller than the analogue's 5


def test_an_operator_sees_a_two_robot_fleet_move_on_the_map_with_battery_state_request_and_mind(graph, tmp_path,
                                                                                                 browser):
    """launch/fleet_sim.launch robots:=2 (one sim, two robot graphs, the dispatcher) with web.launch beside it."""
    from mailbot_perception.maps import load_map
    repo = Path(__file__).resolve().parents[4]
    posts = len(load_map(str(repo / "catkin_ws/src/mailbot_perception/maps/tunnels.yaml")).posts)
    db, port = tmp_path / "requests.db", free_port()
    url = f"http://127.0.0.1:{port}"
    users = UserStore(tmp_path / "users.db")
    for name, role in (("alice", Role.STAFF), ("olga", Role.OPERATOR)):
        users.add_user(name, role, PASSWORD)
    users.close()
    launch = tmp_path / "fleet_web.launch"
    launch.write_text(FLEET_LAUNCH.format(repo=repo, db=db, port=port))
    fleet = graph.run("roslaunch", str(launch), name="fleet")
    assert wait_for(lambda: up(url), 180), fleet.log_path.read_text()[-3000:]

    context = browser.new_context(viewport=DESKTOP)
    context.add_init_script(RECORD_POSES)
    olga = log_in_context(context, url, "olga")
    # one job near each robot's dock (mailbot1: mailroom, mailbot2: t24), so both move
    for sender, receiver in (("t00", "t01"), ("t14", "t24")):
        made = olga.evaluate("""([s, r]) => fetch('/api/requests', {method: 'POST', headers: {'Content-Type':
            'application/json', 'X-CSRF-Token': document.getElementById('who').dataset.csrf},
            body: JSON.stringify({sender: s, receiver: r})}).then(x => x.status)""", [sender, receiver])
        assert made == 201
    both = "['mailbot1', 'mailbot2']"
    until(olga, f"{both}.every(n => document.querySelector('#map g.robot[data-robot=' + n + ']'))", 180)
    until(olga, f"{both}.every(n => document.querySelector('#robots tr[data-robot=' + n + ']').innerText"
                ".match(/#[12] t/))", 240)
    # moving, both: POSE_EVENTS pose events each, then their rate on the poses' own clock (sim time)
    until(olga, f"{both}.every(n => (window.poseEvents[n] || []).length >= {POSE_EVENTS} && "
                f"new Set(window.poseEvents[n].map(e => e[1] + ',' + e[2])).size >= 5)", 300)
    events = olga.evaluate("window.poseEvents")
    for name in FLEET:
        stamps = sorted({e[0] for e in events[name]})
        assert len(stamps) >= POSE_EVENTS // 2, (name, len(stamps), len(events[name]))
        rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        print(f"{name}: {rate:.2f} pose updates per sim second ({len(stamps)} stamps, {len(events[name])} events)")
        assert rate >= 2.0, f"{name}: {rate:.2f} pose updates per second"
        assert all(0.0 < e[3] <= 1.0 for e in events[name]), events[name][-1]
    for name in FLEET:
        cells = olga.locator(f'#robots tr[data-robot="{name}"] td').all_inner_texts()
        assert cells[0] == name and cells[1].endswith(" %") and cells[3] != "-", cells
        # at its pose: the glyph is where the last robots event put it (map frame, data-x/y), both read
        # in one script (read one after the other, an event that came in between moved the robot on)
        drawn, last = olga.evaluate(f"""() => {{
            const g = document.querySelector('#map g.robot[data-robot="{name}"]');
            return [[Number(g.dataset.x), Number(g.dataset.y)], window.poseEvents['{name}'].slice(-1)[0]];
        }}""")
        assert tuple(drawn) == (last[1], last[2])
    assert olga.locator("#robots tbody tr").count() == 2
    olga.select_option("#mind-robot", "mailbot2")
    until(olga, "document.getElementById('mind').textContent.includes('agent mailbot2')", 120)
    assert "beliefs (" in olga.inner_text("#mind")
    check_map_shot(fleet_shot(olga, "fleet-operator-desktop.png", FLEET), olga, posts, FLEET_POST_PX)
    phone = log_in(browser, url, "olga", PHONE)
    until(phone, f"{both}.every(n => document.querySelector('#map g.robot[data-robot=' + n + ']'))", 60)
    check_map_shot(fleet_shot(phone, "fleet-operator-phone.png", FLEET), phone, posts, FLEET_POST_PX)


@pytest.fixture
def served_web(clocked_web, clock):
    """The app under uvicorn in this process, over the dispatcher's core, on a clock the test moves."""
    import threading

    import uvicorn
    web = clocked_web
    port = free_port()
    server = uvicorn.Server(uvicorn.Config(web.app, host="127.0.0.1", port=port, log_level="warning"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    assert wait_for(lambda: up(f"http://127.0.0.1:{port}"), 30)
    try:
        yield web, clock, f"http://127.0.0.1:{port}"
    finally:
        server.should_exit = True
        thread.join(10)


def request_assigned_to_mailbot1(web, page):
    """Request 1, post1 -> post4, made on `page`, assigned to mailbot1 (seen at post3) by the core."""
    page.select_option("#sender", "post1")
    page.select_option("#receiver", "post4")
    page.click("#request-form button[type=submit]")
    page.wait_for_selector('#requests tr[data-request="1"]')
    web.dispatch.robot_event(lambda core, now: core.robot_seen("mailbot1", now, post="post3", battery=0.9))
    for name in ("mailbot1", "mailbot2"):
        web.dispatch.core.robots[name].reconciled = True
    web.dispatch.robot_event(lambda core, now: core.dispatch(now))
    until(page, "document.querySelector('#requests tr[data-request=\"1\"]').innerText.includes('assigned')", 30)


def test_staff_are_told_on_the_page_and_by_a_notification_when_a_request_is_late(served_web, browser):
    web, clock, url = served_web
    alice, bob = log_in(browser, url, "alice"), log_in(browser, url, "bob")
    request_assigned_to_mailbot1(web, alice)
    eta = web.hub.request(1).eta_pickup
    clock.now = eta + 61.0
    assert web.hub.check_late(clock.now) == [1]            # what the server node does at each step
    until(alice, "window.mailbotNotices.some(n => n.includes(': late (pick-up was due at'))", 30)
    assert "(late)" in alice.inner_text('#requests tr[data-request="1"]')
    assert any(": late (pick-up was due at" in n for n in alice.evaluate("window.shownNotifications"))
    late = log_in(browser, url, "alice")                  # a page opened later is told too, once
    until(late, "window.mailbotNotices.length > 0", 30)
    assert [n for n in late.evaluate("window.mailbotNotices") if ": late" in n] == [
        n for n in alice.evaluate("window.mailbotNotices") if ": late" in n]
    assert bob.evaluate("window.mailbotNotices") == [] and bob.evaluate("window.shownNotifications") == []


def test_staff_are_told_on_the_page_and_by_a_notification_when_a_request_failed(served_web, browser):
    web, clock, url = served_web
    alice, bob = log_in(browser, url, "alice"), log_in(browser, url, "bob")
    request_assigned_to_mailbot1(web, alice)
    # the robot loses the line on every attempt: reassigned (to it, the only one seen) until the last
    attempts = web.dispatch.core.config.max_attempts
    for _ in range(attempts):
        web.dispatch.robot_event(lambda core, now: core.mission_failed(
            "mailbot1", "reported mailUpdate(failed,lineLost)", now))
    until(alice, "window.mailbotNotices.some(n => n.includes(': failed ('))", 30)
    [told] = [n for n in alice.evaluate("window.mailbotNotices") if ": failed (" in n]
    assert f"gave up after {attempts} attempts" in told and "lineLost" in told, told
    assert "mailbot: " + told in alice.evaluate("window.shownNotifications")   # the notification names the service
    assert "failed" in alice.inner_text('#requests tr[data-request="1"]')
    assert bob.evaluate("window.mailbotNotices") == [] and bob.evaluate("window.shownNotifications") == []
