"""The web app: pages, the JSON API (its OpenAPI description at /api/openapi.json, read at /docs)
and live updates by server-sent events, over an injected `Dispatch` and `LiveHub` (no ROS here).

Who may do what: nothing but /login and /static without a session cookie (HttpOnly, SameSite=Strict)
or an API token (`Authorization: Bearer ...`). Every state-changing call with a session carries its
CSRF token (the `X-CSRF-Token` header, or the form's `csrf` field); a token is no ambient credential,
so token calls need none. Staff see and cancel only their own requests; operators see everything.
New requests are rate limited per user (429 with Retry-After).
"""
from __future__ import annotations

import asyncio
import hmac
import secrets
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, List, Optional

from fastapi import Depends, FastAPI, Form, HTTPException, Request
from fastapi.responses import HTMLResponse, JSONResponse, RedirectResponse, Response, StreamingResponse
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel, Field

from mailbot_perception.maps import Map
from mailbot_web import pages
from mailbot_web.dispatch import Dispatch, ServiceError
from mailbot_web.hub import LiveHub, sse
from mailbot_web.late import LATE_AFTER_S
from mailbot_web.mapsvg import map_svg
from mailbot_web.ratelimit import RateLimit
from mailbot_web.users import User, UserStore

SESSION_COOKIE = "mb_session"
LOGIN_COOKIE = "mb_login"       # the login form's CSRF token (there is no session yet)
KEEPALIVE_S = 15.0
UNSAFE = {"POST", "PUT", "PATCH", "DELETE"}
SECURITY_HEADERS = {
    # everything comes from this server; no inline script (pages pass their data in data-* attributes)
    "Content-Security-Policy": "default-src 'self'; img-src 'self' data:; object-src 'none'; frame-ancestors 'none'; "
                               "base-uri 'none'; form-action 'self'",
    "X-Content-Type-Options": "nosniff",
    "X-Frame-Options": "DENY",
    "Referrer-Policy": "same-origin",
}


def static_dir() -> Path:
    """The package's static/: beside src/ in the source tree, in its share in an install."""
    here = Path(__file__).resolve().parents[2] / "static"
    if here.is_dir():
        return here
    from mailbot_common.share import share_dir
    return share_dir("mailbot_web") / "static"


@dataclass(frozen=True)
class Caller:
    user: User
    csrf: Optional[str]     # None for an API token


class NewRequest(BaseModel):
    sender: str = Field(min_length=1, max_length=64)
    receiver: str = Field(min_length=1, max_length=64)
    urgent: bool = False
    note: str = Field("", max_length=500)


class ApiToken(BaseModel):
    label: str = Field("", max_length=100)


@dataclass
class WebConfig:
    requests_limit: RateLimit
    login_limit: RateLimit
    secure_cookies: bool = False    # set behind TLS: the cookies then never travel in clear
    clock: Callable[[], float] = field(default=time.time)   # the dispatcher's estimates' clock
    late_after_s: float = LATE_AFTER_S


def create_app(users: UserStore, dispatch: Dispatch, hub: LiveHub, world: Map, config: WebConfig) -> FastAPI:
    app = FastAPI(title="mailbot mail service", version="1", docs_url=None, redoc_url=None,
                  openapi_url=None, description=__doc__.split("\n\n")[0])
    svg = map_svg(world)
    app.mount("/static", StaticFiles(directory=str(static_dir())), name="static")

    @app.middleware("http")
    async def security_headers(request: Request, call_next):
        response = await call_next(request)
        for k, v in SECURITY_HEADERS.items():
            response.headers.setdefault(k, v)
        if not request.url.path.startswith("/static/"):
            response.headers.setdefault("Cache-Control", "no-store")
        return response

    # -- who is calling ---------------------------------------------------------------------------
    def caller(request: Request) -> Caller:
        auth = request.headers.get("authorization", "")
        if auth.lower().startswith("bearer "):
            user = users.token_user(auth[7:].strip())
            if user is None:
                raise HTTPException(401, "unknown API token")
            return Caller(user, None)
        sid = request.cookies.get(SESSION_COOKIE)
        session = users.session(sid) if sid else None
        if session is None:
            raise HTTPException(401, "log in first (POST /login) or send an API token")
        return Caller(session.user, session.csrf)

    async def writer(request: Request, who: Caller = Depends(caller)) -> Caller:
        if who.csrf is not None:
            sent = request.headers.get("x-csrf-token")
            if sent is None and request.headers.get("content-type", "").startswith(
                    ("application/x-www-form-urlencoded", "multipart/form-data")):
                sent = (await request.form()).get("csrf")
            if not sent or not hmac.compare_digest(str(sent), who.csrf):
                raise HTTPException(403, "missing or wrong CSRF token")
        return who

    def operator(who: Caller = Depends(caller)) -> Caller:
        if not who.user.operator:
            raise HTTPException(403, "operators only")
        return who

    def page_user(request: Request) -> Optional[Caller]:
        try:
            return caller(request)
        except HTTPException:
            return None

    # -- pages ------------------------------------------------------------------------------------
    @app.get("/login", response_class=HTMLResponse, include_in_schema=False)
    def login_page(request: Request) -> HTMLResponse:
        token = secrets.token_urlsafe(24)
        response = HTMLResponse(pages.login(token))
        response.set_cookie(LOGIN_COOKIE, token, httponly=True, samesite="strict", secure=config.secure_cookies,
                            path="/login")
        return response

    @app.post("/login", include_in_schema=False)
    def login(request: Request, name: str = Form(..., max_length=64), password: str = Form(..., max_length=200),
              csrf: str = Form("")) -> Response:
        expected = request.cookies.get(LOGIN_COOKIE, "")
        if not expected or not hmac.compare_digest(csrf, expected):
            return HTMLResponse(pages.login(secrets.token_urlsafe(24), "the form expired: log in again"), 403)
        wait = config.login_limit.allow("login:" + name)
        if wait:
            return HTMLResponse(pages.login(expected, f"too many attempts: wait {wait:.0f} s"), 429,
                                headers={"Retry-After": str(int(wait) + 1)})
        user = users.check_password(name, password)
        if user is None:
            return HTMLResponse(pages.login(expected, "wrong name or password"), 401)
        response = RedirectResponse("/", 303)
        response.set_cookie(SESSION_COOKIE, users.open_session(user), httponly=True, samesite="strict",
                            secure=config.secure_cookies, path="/")
        response.delete_cookie(LOGIN_COOKIE, path="/login")
        return response

    @app.post("/logout", include_in_schema=False)
    def logout(request: Request, who: Caller = Depends(writer)) -> Response:
        sid = request.cookies.get(SESSION_COOKIE)
        if sid:
            users.close_session(sid)
        response = RedirectResponse("/login", 303)
        response.delete_cookie(SESSION_COOKIE, path="/")
        return response

    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    def home(request: Request) -> Response:
        who = page_user(request)
        if who is None:
            return RedirectResponse("/login", 303)
        return HTMLResponse(pages.main(who.user, who.csrf or "", svg, sorted(world.posts), world.docks))

    @app.get("/docs", response_class=HTMLResponse, include_in_schema=False)
    def docs(request: Request) -> Response:
        if page_user(request) is None:
            return RedirectResponse("/login", 303)
        return HTMLResponse(pages.docs())

    @app.get("/api/openapi.json", include_in_schema=False)
    def openapi(who: Caller = Depends(caller)) -> JSONResponse:
        return JSONResponse(app.openapi())

    # -- the API ----------------------------------------------------------------------------------
    @app.get("/api/me", summary="who you are, and your session's CSRF token")
    def me(who: Caller = Depends(caller)) -> dict:
        return {"name": who.user.name, "role": who.user.role.value, "csrf": who.csrf}

    @app.get("/api/map", summary="the map: posts, docks and the map as SVG")
    def the_map(who: Caller = Depends(caller)) -> dict:
        return {"name": world.name, "posts": sorted(world.posts), "docks": list(world.docks), "svg": svg}

    @app.get("/api/requests", summary="your requests (operators: every request), oldest first")
    def list_requests(who: Caller = Depends(caller)) -> List[dict]:
        hub.check_late(config.clock(), config.late_after_s)   # a page (re)loaded is told at once
        notes = users.notes()
        return [dict(r.json(), note=notes.get(r.id, r.note)) for r in hub.requests_for(who.user)]

    def owned(rid: int, who: Caller):
        r = hub.request(rid)
        if r is None:
            raise HTTPException(404, f"no request {rid}")
        if not who.user.operator and r.requester != who.user.name:
            raise HTTPException(403, f"request {rid} is not yours")
        return r

    @app.get("/api/requests/{rid}", summary="one request, with its history")
    def get_request(rid: int, who: Caller = Depends(caller)) -> dict:
        r = owned(rid, who)
        return dict(r.json(), note=users.notes().get(rid, r.note))

    @app.post("/api/requests", status_code=201, summary="ask for a pick-up at sender, delivered to receiver")
    def new_request(body: NewRequest, who: Caller = Depends(writer)) -> dict:
        wait = config.requests_limit.allow(who.user.name)
        if wait:
            raise HTTPException(429, f"too many requests: try again in {wait:.0f} s",
                                headers={"Retry-After": str(int(wait) + 1)})
        try:
            view = dispatch.request(body.sender, body.receiver, who.user.name, body.urgent)
        except ServiceError as err:
            raise HTTPException(400, str(err)) from None
        except TimeoutError as err:
            raise HTTPException(503, f"the dispatcher did not answer: {err}") from None
        if body.note:
            users.set_note(view.id, who.user.name, body.note)
            view.note = body.note
        hub.put_request(view)
        if body.note:
            hub.put_note(view.id, body.note)
        return (hub.request(view.id) or view).json()

    @app.post("/api/requests/{rid}/cancel", summary="cancel a request (yours, unless you are an operator)")
    def cancel_request(rid: int, who: Caller = Depends(writer)) -> dict:
        owned(rid, who)
        try:
            view = dispatch.cancel(rid, who.user.name)
        except ServiceError as err:
            raise HTTPException(409, str(err)) from None
        except TimeoutError as err:
            raise HTTPException(503, f"the dispatcher did not answer: {err}") from None
        hub.put_request(view)
        return (hub.request(rid) or view).json()

    @app.get("/api/robots", summary="every robot: pose on the map, battery, post, state")
    def robots(who: Caller = Depends(caller)) -> List[dict]:
        return [r.json() for r in hub.robot_list()]

    @app.get("/api/robots/{name}/mind", summary="a robot's mind: beliefs, intentions, last actions (operators)")
    def mind(name: str, who: Caller = Depends(operator)) -> dict:
        if name not in hub.robots:
            raise HTTPException(404, f"no robot {name!r}")
        return {"robot": name, "text": hub.minds.get(name, "")}

    @app.post("/api/tokens", status_code=201, summary="a new API token for yourself (shown once)")
    def new_token(body: ApiToken, who: Caller = Depends(writer)) -> dict:
        return {"token": users.new_token(who.user.name, body.label)}

    @app.get("/api/events", summary="live updates (text/event-stream): request, robots, mind events")
    async def events(request: Request, who: Caller = Depends(caller)) -> StreamingResponse:
        client = hub.connect(who.user, asyncio.get_running_loop())

        async def stream():
            try:
                yield "retry: 2000\n\n" + sse("hello", {"name": who.user.name, "role": who.user.role.value})
                while not client.dropped:
                    try:
                        yield await asyncio.wait_for(client.queue.get(), KEEPALIVE_S)
                    except asyncio.TimeoutError:
                        yield ": keep-alive\n\n"
            finally:
                hub.disconnect(client)

        return StreamingResponse(stream(), media_type="text/event-stream", headers={"X-Accel-Buffering": "no"})

    return app
