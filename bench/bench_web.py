#!/usr/bin/env python3
"""mailbot_web speed (issue 16), on loopback: 100 concurrent live-update (SSE) clients, a state change
reaches them all with p99 <= 500 ms; a page load p99 <= 200 ms; the server's CPU printed.

The server is the web app under uvicorn in a process of its own (so its CPU is its own), over the
dispatcher's core on a real SQLite store (`CoreDispatch`, no ROS). A state change is a new request
made through the API; its latency is from just before the POST to the moment each of the 100
clients (operators, who see every request) has read its `request` event off the stream. A page
load is GET / with a session, then its stylesheet and script, one after the other.
"""
from __future__ import annotations

import asyncio
import json
import os
import shutil
import socket
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
CLIENTS, CHANGES, PAGES = 100, 60, 300
PASSWORD = "bench password"


def _serve(directory: Path, port: int) -> None:
    import uvicorn

    from mailbot_perception.maps import default_map_path, load_map
    from mailbot_service.store import RequestStore
    from mailbot_web.app import WebConfig, create_app
    from mailbot_web.dispatch import CoreDispatch
    from mailbot_web.hub import LiveHub
    from mailbot_web.ratelimit import RateLimit
    from mailbot_web.users import UserStore
    world = load_map(default_map_path())
    hub = LiveHub(["mailbot1"])
    dispatch = CoreDispatch(RequestStore(directory / "requests.db"), world, ["mailbot1"], hub)
    app = create_app(UserStore(directory / "users.db"), dispatch, hub, world,
                     WebConfig(RateLimit(10 ** 6, 1.0), RateLimit(10 ** 6, 1.0)))
    uvicorn.run(app, host="127.0.0.1", port=port, log_level="warning", access_log=False)


def _cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


async def _http(port: int, method: str, path: str, headers: dict, body: bytes = b""):
    reader, writer = await asyncio.open_connection("127.0.0.1", port)
    head = f"{method} {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nContent-Length: {len(body)}\r\n"
    head += "".join(f"{k}: {v}\r\n" for k, v in headers.items()) + "\r\n"
    writer.write(head.encode() + body)
    await writer.drain()
    data = await reader.read()
    writer.close()
    status = int(data.split(b" ", 2)[1])
    return status, data.split(b"\r\n\r\n", 1)[1]


class SseClient:
    """One live-update client: a raw connection, events parsed as they arrive, their arrival times."""

    def __init__(self, port: int, auth: dict) -> None:
        self.port, self.auth = port, auth
        self.seen: dict = {}          # request id -> monotonic time of its first event
        self.ready = asyncio.Event()

    async def run(self) -> None:
        reader, writer = await asyncio.open_connection("127.0.0.1", self.port)
        head = "GET /api/events HTTP/1.1\r\nHost: 127.0.0.1\r\n" + "".join(f"{k}: {v}\r\n" for k, v in self.auth.items())
        writer.write((head + "\r\n").encode())
        await writer.drain()
        event = None
        try:
            while True:
                line = await reader.readline()
                if not line:
                    return
                line = line.strip()
                if line.startswith(b"event: "):
                    event = line[7:]
                    if event == b"hello":
                        self.ready.set()
                elif line.startswith(b"data: ") and event == b"request":
                    rid = json.loads(line[6:])["id"]
                    self.seen.setdefault(rid, time.monotonic())
        finally:
            writer.close()


def _p(values, q):
    return statistics.quantiles(values, n=100, method="inclusive")[q - 1] if len(values) > 1 else values[0]


async def _measure(port: int, token: str, cookie: str, card) -> None:
    auth = {"Authorization": f"Bearer {token}"}
    clients = [SseClient(port, auth) for _ in range(CLIENTS)]
    tasks = [asyncio.create_task(c.run()) for c in clients]
    await asyncio.wait_for(asyncio.gather(*(c.ready.wait() for c in clients)), 30)
    latencies, worst, missed = [], [], 0
    body = json.dumps({"sender": "post1", "receiver": "post4"}).encode()
    for i in range(CHANGES):
        t0 = time.monotonic()
        status, answer = await _http(port, "POST", "/api/requests", dict(auth, **{"Content-Type": "application/json"}),
                                     body)
        assert status == 201, (status, answer)
        rid = json.loads(answer)["id"]
        deadline = t0 + 5.0
        while time.monotonic() < deadline and any(rid not in c.seen for c in clients):
            await asyncio.sleep(0.002)
        got = [c.seen[rid] - t0 for c in clients if rid in c.seen]
        missed += CLIENTS - len(got)
        latencies += got
        worst.append(max(got) if got else 5.0)
        await asyncio.sleep(0.05)
    for t in tasks:
        t.cancel()
    await asyncio.gather(*tasks, return_exceptions=True)
    p99 = _p(latencies, 99) * 1000
    card.at_most("sse_fanout_p99_ms", p99, 500, detail=f"{CLIENTS} clients x {CHANGES} state changes, "
                 f"p50 {_p(latencies, 50) * 1000:.1f} ms, slowest change {max(worst) * 1000:.1f} ms")
    card.expect("sse_events_missed", str(missed), missed == 0, "0")

    pages, html_only = [], []
    for _ in range(PAGES):
        t0 = time.monotonic()
        status, _ = await _http(port, "GET", "/", {"Cookie": cookie})
        t1 = time.monotonic()
        assert status == 200
        for path in ("/static/style.css", "/static/app.js"):
            status, _ = await _http(port, "GET", path, {})
            assert status == 200
        pages.append(time.monotonic() - t0)
        html_only.append(t1 - t0)
    card.at_most("page_load_p99_ms", _p(pages, 99) * 1000, 200,
                 detail=f"GET / with its css and js, {PAGES} loads; the page alone p99 {_p(html_only, 99) * 1000:.1f} ms")


def _login_cookie(port: int, name: str) -> str:
    import re

    import httpx
    with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=10) as c:
        csrf = re.search(r'name="csrf" value="([^"]+)"', c.get("/login").text).group(1)
        r = c.post("/login", data={"name": name, "password": PASSWORD, "csrf": csrf})
        assert r.status_code == 303, r.text
        return f"mb_session={c.cookies['mb_session']}"


def main() -> int:
    from _report import Scorecard

    from mailbot_web.users import Role, UserStore
    card = Scorecard()
    directory = HERE.parent / ".ros_home" / "bench" / "web"
    shutil.rmtree(directory, ignore_errors=True)
    directory.mkdir(parents=True)
    users = UserStore(directory / "users.db")
    users.add_user("bench", Role.OPERATOR, PASSWORD)
    token = users.new_token("bench", "bench")
    users.close()
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = subprocess.Popen([sys.executable, __file__, "--serve", str(directory), str(port)])
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                if time.monotonic() > deadline or server.poll() is not None:
                    print("bench_web: the server did not start", file=sys.stderr)
                    return 1
                time.sleep(0.2)
        cookie = _login_cookie(port, "bench")
        cpu0, wall0 = _cpu_s(server.pid), time.monotonic()
        asyncio.run(asyncio.wait_for(_measure(port, token, cookie, card), 300))
        cpu, wall = _cpu_s(server.pid) - cpu0, time.monotonic() - wall0
        card.info("server_cpu_s", f"{cpu:.2f}", f"over {wall:.1f} s of measuring: {100 * cpu / wall:.0f} % of one core")
    finally:
        server.terminate()
        try:
            server.wait(10)
        except subprocess.TimeoutExpired:
            server.kill()
    return card.exit_code()


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--serve":
        _serve(Path(sys.argv[2]), int(sys.argv[3]))
    else:
        sys.exit(main())
