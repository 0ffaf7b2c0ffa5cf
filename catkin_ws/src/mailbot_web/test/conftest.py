"""The web app's test harness: the app on real SQLite files over the dispatcher's core, and clients."""
import re
import time

import pytest
from fastapi.testclient import TestClient

from mailbot_perception.maps import default_map_path, load_map
from mailbot_service.store import RequestStore
from mailbot_web.app import WebConfig, create_app
from mailbot_web.dispatch import CoreDispatch
from mailbot_web.hub import LiveHub
from mailbot_web.ratelimit import RateLimit
from mailbot_web.users import Role, UserStore

PASSWORD = "correct horse"


class Web:
    def __init__(self, tmp_path, requests_limit=100, clock=time.time):
        self.world = load_map(default_map_path())
        self.users = UserStore(tmp_path / "users.db")
        self.store = RequestStore(tmp_path / "requests.db")
        self.hub = LiveHub(["mailbot1", "mailbot2"])
        self.dispatch = CoreDispatch(self.store, self.world, ["mailbot1", "mailbot2"], self.hub, clock)
        self.config = WebConfig(RateLimit(requests_limit, 60.0), RateLimit(20, 60.0), clock=clock)
        self.app = create_app(self.users, self.dispatch, self.hub, self.world, self.config)
        for name, role in (("alice", Role.STAFF), ("bob", Role.STAFF), ("olga", Role.OPERATOR)):
            self.users.add_user(name, role, PASSWORD)

    def client(self, name=None) -> TestClient:
        c = TestClient(self.app, follow_redirects=False)
        if name:
            self.login(c, name, PASSWORD)
        return c


    @staticmethod
    def login(client, name, password):
        page = client.get("/login")
        csrf = re.search(r'name="csrf" value="([^"]+)"', page.text).group(1)
        return client.post("/login", data={"name": name, "password": password, "csrf": csrf})

    @staticmethod
    def csrf(client) -> str:
        return client.get("/api/me").json()["csrf"]

    def post(self, client, path, body=None, csrf=True):
        """POST JSON with the session's CSRF token (csrf=True), none (None) or the given one."""
        token = self.csrf(client) if csrf is True else csrf
        headers = {"X-CSRF-Token": token} if token else {}
        return client.post(path, json=body if body is not None else {}, headers=headers)


def _web(tmp_path, limit, clock=time.time):
    w = Web(tmp_path, requests_limit=limit, clock=clock)
    yield w
    w.users.close()
    w.store.close()


@pytest.fixture
def web(tmp_path):
    yield from _web(tmp_path, 100)


@pytest.fixture
def strict_web(tmp_path):
    """Three requests a minute per user."""
    yield from _web(tmp_path, 3)


class Clock:
    """A wall clock the test moves: the dispatcher's core and the app read it."""

    def __init__(self, now: float = 1_800_000_000.0) -> None:
        self.now = now

    def __call__(self) -> float:
        return self.now


@pytest.fixture
def clock():
    return Clock()


@pytest.fixture
def clocked_web(tmp_path, clock):
    yield from _web(tmp_path, 100, clock)
