"""The web app without ROS: FastAPI's TestClient on real SQLite files (users and the dispatcher's
store), over the dispatcher's own core in this process (mailbot_web.dispatch.CoreDispatch)."""
import re
import sqlite3

import pytest

from mailbot_service.store import RequestStore
from mailbot_web.app import LOGIN_COOKIE, SESSION_COOKIE
from mailbot_web.mapsvg import map_svg
from mailbot_web.ratelimit import RateLimit, parse_rate
from mailbot_web.users import Role, UserError, UserStore

PASSWORD = "correct horse"


def test_passwords_are_argon2_hashes_and_only_the_right_one_logs_in(web, tmp_path):
    rows = sqlite3.connect(tmp_path / "users.db").execute("SELECT name, role, hash FROM users").fetchall()
    assert {(n, r) for n, r, _ in rows} == {("alice", "staff"), ("bob", "staff"), ("olga", "operator")}
    assert all(h.startswith("$argon2id$") and PASSWORD not in h for _, _, h in rows)
    assert web.users.check_password("alice", PASSWORD).role is Role.STAFF
    assert web.users.check_password("alice", "wrong password") is None
    assert web.users.check_password("nobody", PASSWORD) is None
    with pytest.raises(UserError, match="exists already"):
        web.users.add_user("alice", Role.STAFF, PASSWORD)
    with pytest.raises(UserError, match="at least 8"):
        web.users.add_user("carol", Role.STAFF, "short")
    with pytest.raises(UserError, match="user name"):
        web.users.add_user("x'; DROP TABLE users;--", Role.STAFF, PASSWORD)


def test_login_sets_an_httponly_samesite_session_cookie_and_logout_ends_it(web, tmp_path):
    c = web.client()
    wrong = web.login(c, "alice", "not the password")
    assert wrong.status_code == 401 and "wrong name or password" in wrong.text
    ok = web.login(c, "alice", PASSWORD)
    assert ok.status_code == 303 and ok.headers["location"] == "/"
    cookie = [h for h in ok.headers.get_list("set-cookie") if h.startswith(SESSION_COOKIE + "=")][0]
    assert "HttpOnly" in cookie and "SameSite=strict" in cookie and "Path=/" in cookie
    sid = c.cookies.get(SESSION_COOKIE)
    stored = sqlite3.connect(tmp_path / "users.db").execute("SELECT id_hash FROM sessions").fetchall()
    assert len(stored) == 1 and sid not in stored[0][0]   # the file has the hash, not the id
    assert c.get("/api/me").json()["name"] == "alice"
    assert c.post("/logout", data={"csrf": web.csrf(c)}).status_code == 303
    assert c.get("/api/me").status_code == 401
    c.cookies.set(SESSION_COOKIE, sid)   # the old id is worth nothing now
    assert c.get("/api/me").status_code == 401


def test_the_login_form_needs_its_csrf_token(web):
    c = web.client()
    c.get("/login")
    assert c.post("/login", data={"name": "alice", "password": PASSWORD, "csrf": "forged"}).status_code == 403
    c.cookies.delete(LOGIN_COOKIE, path="/login")
    assert c.post("/login", data={"name": "alice", "password": PASSWORD, "csrf": ""}).status_code == 403
    assert c.get("/api/me").status_code == 401


def test_staff_request_and_see_only_their_own_requests(web):
    alice, bob, olga = web.client("alice"), web.client("bob"), web.client("olga")
    made = web.post(alice, "/api/requests", {"sender": "post1", "receiver": "post4", "note": "two letters"})
    assert made.status_code == 201, made.text
    r = made.json()
    assert (r["sender"], r["receiver"], r["requester"], r["state"], r["note"]) == \
        ("post1", "post4", "alice", "queued", "two letters")
    assert [x.requester for x in RequestStore(web.store.path).all()] == ["alice"]   # in the dispatcher's store
    assert web.post(bob, "/api/requests", {"sender": "post2", "receiver": "post3", "urgent": True}).status_code == 201
    assert [x["id"] for x in alice.get("/api/requests").json()] == [1]
    assert [x["id"] for x in bob.get("/api/requests").json()] == [2]
    assert [x["id"] for x in olga.get("/api/requests").json()] == [1, 2]
    assert bob.get("/api/requests/1").status_code == 403
    assert bob.get("/api/requests/9").status_code == 404
    refused = web.post(bob, "/api/requests/1/cancel")
    assert refused.status_code == 403 and "not yours" in refused.json()["detail"]
    assert RequestStore(web.store.path).get(1).state.value == "queued"
    done = web.post(alice, "/api/requests/1/cancel")
    assert done.status_code == 200 and done.json()["state"] == "cancelled"
    again = web.post(alice, "/api/requests/1/cancel")
    assert again.status_code == 409 and "already cancelled" in again.json()["detail"]
    assert web.post(olga, "/api/requests/2/cancel").json()["state"] == "cancelled"   # an operator may


def test_a_refused_request_says_why_and_stores_nothing(web):
    alice = web.client("alice")
    bad = web.post(alice, "/api/requests", {"sender": "post1", "receiver": "lab"})
    assert bad.status_code == 400 and "receiver: 'lab' is not a post of map 'analogue'" in bad.json()["detail"]
    same = web.post(alice, "/api/requests", {"sender": "post3", "receiver": "post3"})
    assert same.status_code == 400 and "same post" in same.json()["detail"]
    assert web.post(alice, "/api/requests", {"sender": "post1"}).status_code == 422
    assert RequestStore(web.store.path).all() == []


def test_request_history_follows_the_robot_and_only_operators_read_minds(web):
    alice, olga = web.client("alice"), web.client("olga")
    web.post(alice, "/api/requests", {"sender": "post1", "receiver": "post4"})
    web.dispatch.robot_event(lambda core, now: core.robot_seen("mailbot1", now, post="post3", battery=0.9))
    for name in ("mailbot1", "mailbot2"):   # the in-process core knows no reasoner URIs
        web.dispatch.core.robots[name].reconciled = True
    web.dispatch.robot_event(lambda core, now: core.dispatch(now))
    r = alice.get("/api/requests/1").json()
    assert r["state"] == "assigned" and r["robot"] == "mailbot1", r
    assert [h["state"] for h in r["history"]] == ["queued", "assigned"]
    web.hub.put_robot("mailbot1", x=1.5, y=1.5, yaw=0.0, battery=0.9, post="post3")
    web.hub.put_mind("mailbot1", "agent mailbot1, cycle 3\nbeliefs (1):\n  at(post3)\n")
    assert [(b["name"], b["x"]) for b in alice.get("/api/robots").json()] == [("mailbot1", 1.5), ("mailbot2", None)]
    assert alice.get("/api/robots/mailbot1/mind").status_code == 403
    assert "at(post3)" in olga.get("/api/robots/mailbot1/mind").json()["text"]
    assert olga.get("/api/robots/nosuch/mind").status_code == 404


def test_api_tokens_work_without_a_session_or_csrf_and_a_wrong_one_is_refused(web):
    alice = web.client("alice")
    token = web.post(alice, "/api/tokens", {"label": "campus system"}).json()["token"]
    api = web.client()
    headers = {"Authorization": f"Bearer {token}"}
    made = api.post("/api/requests", json={"sender": "post2", "receiver": "post4"}, headers=headers)
    assert made.status_code == 201 and made.json()["requester"] == "alice"
    assert [r["id"] for r in api.get("/api/requests", headers=headers).json()] == [1]
    assert api.get("/api/requests", headers={"Authorization": "Bearer mbt_guessed"}).status_code == 401
    assert web.users.token_user(token).name == "alice"
    stored = sqlite3.connect(web.users.path).execute("SELECT token_hash FROM tokens").fetchall()
    assert len(stored) == 1 and token not in stored[0][0]
    # a token is its user's, no more: bob's may neither read nor cancel alice's request
    bobs = {"Authorization": "Bearer " + web.post(web.client("bob"), "/api/tokens", {}).json()["token"]}
    assert api.get("/api/requests", headers=bobs).json() == []
    assert api.get("/api/requests/1", headers=bobs).status_code == 403
    assert api.post("/api/requests/1/cancel", headers=bobs).status_code == 403
    assert api.post("/api/requests/1/cancel", headers=headers).json()["state"] == "cancelled"


def test_the_map_is_drawn_with_its_tape_posts_and_docks(web):
    svg = map_svg(web.world)
    assert svg.count('<g class="post"') == 5 and svg.count('class="dock"') == 1
    assert svg.count("<polyline") == len(web.world.edges)
    # post1 (0, 3) is top left, post4 (1.5, 0) bottom right: y is flipped for SVG
    p1 = re.search(r'data-post="post1".*?cx="([\d.]+)" cy="([\d.]+)"', svg).groups()
    p4 = re.search(r'data-post="post4".*?cx="([\d.]+)" cy="([\d.]+)"', svg).groups()
    assert float(p1[0]) < float(p4[0]) and float(p1[1]) < float(p4[1])
    page = web.client("olga").get("/")
    assert page.status_code == 200 and svg in page.text and 'id="robots-panel"' in page.text
    assert 'id="robots-panel"' not in web.client("alice").get("/").text


def test_the_rate_limit_counts_per_user_in_a_sliding_window():
    now = [0.0]
    rate = RateLimit(2, 10.0, clock=lambda: now[0])
    assert rate.allow("a") == 0 and rate.allow("a") == 0
    assert rate.allow("a") == pytest.approx(10.0)
    assert rate.allow("b") == 0
    now[0] = 10.5
    assert rate.allow("a") == 0
    assert parse_rate("5/30").limit == 5
    with pytest.raises(ValueError, match="COUNT/SECONDS"):
        parse_rate("five")


def test_adduser_adds_users_with_a_role_and_refuses_bad_ones(tmp_path):
    import subprocess
    db = tmp_path / "users.db"

    def adduser(*args, password="s3cret-enough"):
        return subprocess.run(["rosrun", "mailbot_web", "adduser", *args, "--db", str(db), "--password-stdin"],
                              input=password + "\n", capture_output=True, text=True, timeout=60)
    ok = adduser("carol", "--role", "staff")
    assert ok.returncode == 0 and f"carol (staff) added to {db}" in ok.stdout, ok.stderr
    assert adduser("olga", "--role", "operator").returncode == 0
    twice = adduser("carol")
    assert twice.returncode == 2 and "user 'carol' exists already" in twice.stderr
    role = adduser("dave", "--role", "admin")
    assert role.returncode == 2 and "role must be one of staff, operator, not 'admin'" in role.stderr
    short = adduser("erin", password="short")
    assert short.returncode == 2 and "at least 8 characters" in short.stderr
    token = subprocess.run(["rosrun", "mailbot_web", "adduser", "carol", "--token", "mail room", "--db", str(db)],
                           capture_output=True, text=True, timeout=60)
    store = UserStore(db)
    assert [(u.name, u.role.value) for u in store.users()] == [("carol", "staff"), ("olga", "operator")]
    assert store.check_password("carol", "s3cret-enough").name == "carol"
    assert store.token_user(token.stdout.strip()).name == "carol"


def test_a_request_past_its_estimated_pick_up_is_late_once_and_only_its_requester_is_told(clocked_web, clock):
    import asyncio
    import json

    from mailbot_web.late import LATE_AFTER_S
    from mailbot_web.users import User
    web = clocked_web
    alice, bob = web.client("alice"), web.client("bob")
    assert web.post(alice, "/api/requests", {"sender": "post1", "receiver": "post4"}).status_code == 201
    web.dispatch.robot_event(lambda core, now: core.robot_seen("mailbot1", now, post="post3", battery=0.9))
    for name in ("mailbot1", "mailbot2"):
        web.dispatch.core.robots[name].reconciled = True
    web.dispatch.robot_event(lambda core, now: core.dispatch(now))
    r = alice.get("/api/requests/1").json()
    assert r["state"] == "assigned" and r["eta_pickup"] > clock.now, r

    async def watch():
        loop = asyncio.get_running_loop()
        a, b = web.hub.connect(User("alice", Role.STAFF), loop), web.hub.connect(User("bob", Role.STAFF), loop)
        clock.now = r["eta_pickup"] + LATE_AFTER_S        # on the grace's edge: not yet
        assert web.hub.check_late(clock.now) == []
        assert alice.get("/api/requests").json()[0]["late"] == ""
        clock.now += 1.0
        listed = alice.get("/api/requests").json()[0]     # a page loaded now is told at once
        assert listed["late"].startswith("pick-up was due at "), listed
        assert web.hub.check_late(clock.now) == []        # told once, not at every check
        await asyncio.sleep(0)
        told = [json.loads(e.split("\n")[1][6:]) for e in drain(a)]
        assert [(e["id"], e["late"] != "") for e in told] == [(1, True)]
        assert drain(b) == []                             # not bob's request
        assert bob.get("/api/requests").json() == []
        web.post(alice, "/api/requests/1/cancel")         # finished: no longer late
        assert web.hub.check_late(clock.now) == [] and alice.get("/api/requests/1").json()["late"] == ""
    asyncio.run(watch())


def drain(client):
    out = []
    while not client.queue.empty():
        out.append(client.queue.get_nowait())
    return out


def test_lateness_is_judged_on_the_pick_up_then_on_the_delivery_estimate():
    from mailbot_web.late import late_reason
    from mailbot_web.views import RequestView

    def view(state, pickup, delivery):
        return RequestView(1, "post1", "post4", "alice", "normal", 0.0, 0.0, state, "mailbot1", 1, pickup, delivery,
                           False, "")
    assert late_reason(view("assigned", 100.0, 500.0), 161.0, 60.0).startswith("pick-up was due at")
    assert late_reason(view("collecting", 100.0, 500.0), 159.0, 60.0) == ""
    assert late_reason(view("carrying", 100.0, 500.0), 400.0, 60.0) == ""         # picked up: the delivery counts
    assert late_reason(view("carrying", 100.0, 500.0), 561.0, 60.0).startswith("delivery was due at")
    assert late_reason(view("queued", 0.0, 0.0), 1e12, 60.0) == ""                 # nothing estimated
    assert late_reason(view("delivered", 100.0, 500.0), 1e12, 60.0) == ""
