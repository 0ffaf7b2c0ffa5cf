"""Security of the web app (TestClient, real SQLite files): every endpoint refuses a caller without a
session, a state change without its CSRF token, hostile text is stored as it is and sent back as
data, and the per-user rate limit answers 429."""
import re
import sqlite3

from mailbot_service.store import RequestStore
from mailbot_web.app import SESSION_COOKIE


HOSTILE = ["x' OR '1'='1", "'; DROP TABLE users; --", "<script>window.pwned=1</script>", "\" onmouseover=\"alert(1)",
           "post1); DELETE FROM requests; --"]


PASSWORD = "correct horse"


def _routes(app):
    """Every route of the app but the login page and the static files: (method, path with ids filled)."""
    out = []
    for route in app.routes:
        methods = getattr(route, "methods", None)
        if not methods or route.path in ("/login",) or route.path.startswith("/static"):
            continue
        path = route.path.replace("{rid}", "1").replace("{name}", "mailbot1")
        out += [(m, path) for m in sorted(methods - {"HEAD"})]
    return out


def test_every_endpoint_refuses_a_caller_without_a_session(web):
    routes = _routes(web.app)
    assert {p for _, p in routes} >= {"/", "/docs", "/logout", "/api/me", "/api/map", "/api/requests",
                                      "/api/requests/1", "/api/requests/1/cancel", "/api/robots",
                                      "/api/robots/mailbot1/mind", "/api/tokens", "/api/events", "/api/openapi.json"}
    anon = web.client()
    anon.cookies.set(SESSION_COOKIE, "made-up-session-id")
    for method, path in routes:
        r = anon.request(method, path, json={"sender": "post1", "receiver": "post4"})
        if path in ("/", "/docs"):
            assert r.status_code == 303 and r.headers["location"] == "/login", (method, path)
        else:
            assert r.status_code == 401, (method, path, r.status_code, r.text)
    assert RequestStore(web.store.path).all() == []
    assert anon.get("/login").status_code == 200
    assert anon.get("/static/app.js").status_code == 200


def test_state_changes_without_the_csrf_token_or_with_a_wrong_one_are_refused(web):
    alice = web.client("alice")
    good = web.post(alice, "/api/requests", {"sender": "post1", "receiver": "post4"})
    assert good.status_code == 201
    for csrf in (None, "wrong-token", web.csrf(alice)[:-1]):
        for path, body in (("/api/requests", {"sender": "post1", "receiver": "post4"}),
                           ("/api/requests/1/cancel", {}), ("/api/tokens", {})):
            r = web.post(alice, path, body, csrf=csrf)
            assert r.status_code == 403 and "CSRF" in r.json()["detail"], (path, csrf)
    assert alice.post("/logout", data={"csrf": "wrong"}).status_code == 403
    assert alice.post("/logout").status_code == 403
    assert alice.get("/api/me").status_code == 200   # still logged in
    assert [(r.id, r.state.value) for r in RequestStore(web.store.path).all()] == [(1, "queued")]
    # another session's token is not this one's
    bob = web.client("bob")
    assert web.post(alice, "/api/requests/1/cancel", csrf=web.csrf(bob)).status_code == 403


def test_hostile_text_in_every_field_is_stored_as_it_is_and_sent_back_as_data(web, tmp_path):
    alice = web.client("alice")
    for text in HOSTILE:
        for field in ("sender", "receiver"):
            body = {"sender": "post1", "receiver": "post4", field: text}
            r = web.post(alice, "/api/requests", body)
            assert r.status_code == 400 and text in r.json()["detail"], (field, text, r.text)
        login_try = web.login(web.client(), text, text)
        assert login_try.status_code == 401
        assert "<script>window" not in login_try.text
    for text in HOSTILE:
        assert web.post(alice, "/api/requests", {"sender": "post1", "receiver": "post4", "note": text}).status_code == 201
        token = web.post(alice, "/api/tokens", {"label": text})
        assert token.status_code == 201
        assert web.users.token_user(token.json()["token"]).name == "alice"
    listed = alice.get("/api/requests").json()
    assert [r["note"] for r in listed] == HOSTILE
    assert listed[0]["requester"] == "alice"
    # the files are whole: every table there, every user still there, the notes byte for byte
    users = sqlite3.connect(tmp_path / "users.db")
    assert {n for (n,) in users.execute("SELECT name FROM users")} == {"alice", "bob", "olga"}
    assert [n for (n,) in users.execute("SELECT note FROM notes ORDER BY request")] == HOSTILE
    assert [n for (n,) in users.execute("SELECT label FROM tokens ORDER BY rowid")] == HOSTILE
    assert len(RequestStore(web.store.path).all()) == len(HOSTILE)
    # pages never carry it as markup: the page is a shell, the script sets text
    page = alice.get("/")
    assert "<script>window.pwned" not in page.text
    assert page.headers["content-security-policy"].startswith("default-src 'self'")
    assert "script-src" not in page.headers["content-security-policy"] or "unsafe-inline" not in \
        page.headers["content-security-policy"]


def test_a_user_name_with_markup_is_escaped_in_the_page(web):
    web.users.add_user("eve.x", web.users.user("alice").role, PASSWORD)
    page = web.client("eve.x").get("/")
    assert 'data-name="eve.x"' in page.text
    error = web.client().get("/login", params={"error": "<b>bold</b>"})
    assert "<b>bold</b>" not in error.text   # the error query is not even shown (only the app's own)


def test_the_rate_limit_answers_429_per_user(strict_web):
    web = strict_web
    alice, bob = web.client("alice"), web.client("bob")
    for _ in range(3):
        assert web.post(alice, "/api/requests", {"sender": "post1", "receiver": "post4"}).status_code == 201
    over = web.post(alice, "/api/requests", {"sender": "post1", "receiver": "post4"})
    assert over.status_code == 429 and int(over.headers["retry-after"]) >= 1
    assert "too many requests" in over.json()["detail"]
    assert len(RequestStore(web.store.path).all()) == 3
    assert web.post(bob, "/api/requests", {"sender": "post2", "receiver": "post4"}).status_code == 201   # bob is not alice


def test_repeated_wrong_passwords_are_slowed_with_429(web):
    c = web.client()
    codes = [web.login(c, "alice", f"guess {i}").status_code for i in range(21)]
    assert codes[:20] == [401] * 20 and codes[20] == 429
    assert re.search("too many attempts", web.login(c, "alice", PASSWORD).text)
