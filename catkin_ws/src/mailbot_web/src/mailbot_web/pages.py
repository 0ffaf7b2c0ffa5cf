"""The pages' HTML: a shell for each page, filled by static/app.js from the API and the event stream.

No inline script or style (the Content-Security-Policy forbids them): what the script needs is in
data-* attributes. Everything that comes from a user is escaped here or set as text by the script.
"""
from __future__ import annotations

from html import escape
from typing import Sequence

from mailbot_web.users import User


def _page(title: str, body: str, cls: str = "") -> str:
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{escape(title)}</title>
<link rel="stylesheet" href="/static/style.css">
<link rel="icon" href="data:,">
</head><body class="{cls}">{body}</body></html>
"""


def login(csrf: str, error: str = "") -> str:
    msg = f'<p class="error" role="alert">{escape(error)}</p>' if error else ""
    return _page("mailbot: log in", f"""
<main class="login"><h1>mailbot mail service</h1>{msg}
<form method="post" action="/login">
  <input type="hidden" name="csrf" value="{escape(csrf)}">
  <label>Name <input name="name" autocomplete="username" required maxlength="64"></label>
  <label>Password <input name="password" type="password" autocomplete="current-password" required></label>
  <button type="submit">Log in</button>
</form></main>""", "login-page")


def _options(names: Sequence[str]) -> str:
    return "".join(f'<option value="{escape(n)}">{escape(n)}</option>' for n in names)


def main(user: User, csrf: str, svg: str, posts: Sequence[str], docks: Sequence[str]) -> str:
    pickable = [p for p in posts if p not in docks] or list(posts)
    operator = user.operator
    robots_panel = """
<section class="panel" id="robots-panel"><h2>Robots</h2>
  <table id="robots"><thead><tr><th>robot</th><th>battery</th><th>post</th><th>state</th><th>request</th></tr></thead>
  <tbody></tbody></table>
  <h3>Mind of <select id="mind-robot"></select></h3><pre id="mind" class="mind">(choose a robot)</pre>
</section>""" if operator else ""
    return _page("mailbot mail service", f"""
<header><h1>mailbot</h1><span id="who" data-name="{escape(user.name)}" data-role="{escape(user.role.value)}"
  data-csrf="{escape(csrf)}">{escape(user.name)} ({escape(user.role.value)})</span>
  <a href="/docs">API</a>
  <form method="post" action="/logout" class="inline"><input type="hidden" name="csrf" value="{escape(csrf)}">
  <button type="submit">Log out</button></form></header>
<div id="notices" aria-live="polite"></div>
<main class="layout">
<section class="panel map-panel"><h2>Tunnel map</h2>{svg}<p class="hint">Click a post: first the pick-up, then the delivery.</p></section>
<section class="panel"><h2>Request a pick-up</h2>
<form id="request-form">
  <label>From <select name="sender" id="sender">{_options(pickable)}</select></label>
  <label>To <select name="receiver" id="receiver">{_options(pickable[1:] + pickable[:1])}</select></label>
  <label class="check"><input type="checkbox" name="urgent" id="urgent"> urgent</label>
  <label>Note <input name="note" id="note" maxlength="500"></label>
  <button type="submit">Request</button> <span id="request-result" role="status"></span>
</form></section>
<section class="panel"><h2>{"Every request" if operator else "Your requests"}</h2>
<table id="requests"><thead><tr><th>#</th><th>from</th><th>to</th><th>state</th><th>robot</th><th>pick-up</th>
<th>delivery</th>{"<th>by</th>" if operator else ""}<th>note</th><th></th></tr></thead><tbody></tbody></table>
<details><summary>History</summary><ol id="history"></ol></details></section>
{robots_panel}
</main>
<script src="/static/app.js"></script>""", "operator" if operator else "staff")


def docs() -> str:
    return _page("mailbot API", """
<header><h1>mailbot API</h1><a href="/">back</a></header>
<main class="docs"><p>OpenAPI description: <a href="/api/openapi.json">/api/openapi.json</a>. Calls from other
systems send <code>Authorization: Bearer TOKEN</code> (a token from <code>POST /api/tokens</code> or
<code>rosrun mailbot_web adduser NAME --token</code>).</p>
<table id="endpoints"><thead><tr><th>method</th><th>path</th><th>what</th></tr></thead><tbody></tbody></table></main>
<script src="/static/docs.js"></script>""")
