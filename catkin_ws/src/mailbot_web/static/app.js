// The mail service's page: requests, the map with its robots, notices; everything from /api and
// the event stream. User text is only ever set as textContent (never parsed as HTML).
"use strict";
(function () {
  const who = document.getElementById("who");
  const me = { name: who.dataset.name, role: who.dataset.role, csrf: who.dataset.csrf };
  const operator = me.role === "operator";
  const svg = document.getElementById("map");
  const NS = "http://www.w3.org/2000/svg";
  const FINISHED = ["delivered", "failed", "cancelled"];
  const requests = new Map();
  const robots = new Map();
  const told = new Map();          // request id -> the notices already given for it
  window.mailbotNotices = [];      // what the page told the user (the browser tests read it)

  async function api(method, path, body) {
    const opts = { method, credentials: "same-origin", headers: {} };
    if (method !== "GET") opts.headers["X-CSRF-Token"] = me.csrf;
    if (body !== undefined) { opts.headers["Content-Type"] = "application/json"; opts.body = JSON.stringify(body); }
    const res = await fetch(path, opts);
    if (res.status === 401) { location.href = "/login"; throw new Error("logged out"); }
    const data = await res.json().catch(() => ({}));
    if (!res.ok) throw new Error(typeof data.detail === "string" ? data.detail : res.status + " " + res.statusText);
    return data;
  }

  function el(tag, text, cls) {
    const e = document.createElement(tag);
    if (text !== undefined) e.textContent = text;
    if (cls) e.className = cls;
    return e;
  }
  const clock = (t) => (t ? new Date(t * 1000).toLocaleTimeString() : "-");

  // -- notices ----------------------------------------------------------------------------------
  function notice(text, kind) {
    window.mailbotNotices.push(text);
    const n = el("div", text, "notice " + (kind || ""));
    document.getElementById("notices").prepend(n);
    if ("Notification" in window && Notification.permission === "granted") {
      try { new Notification("mailbot", { body: text }); } catch (e) { /* a page without the API */ }
    }
  }
  function tell(r, what, text, kind) {
    const done = told.get(r.id) || new Set();
    if (done.has(what)) return;
    done.add(what);
    told.set(r.id, done);
    notice(text, kind);
  }
  function changed(r, before) {
    if (!before || before.state === r.state || r.requester !== me.name && !operator) return;
    const what = "#" + r.id + " " + r.sender + " \u2192 " + r.receiver;
    if (r.state === "carrying" && !r.returning) tell(r, "picked", what + ": picked up by " + r.robot);
    if (r.state === "delivered") tell(r, "delivered", what + ": delivered", "good");
    if (r.state === "failed") tell(r, "failed", what + ": failed (" + r.reason + ")", "bad");
  }
  // the server judges lateness (on the dispatcher's clock, not this browser's): told once per request
  function lateness(r) {
    if (r.late && !FINISHED.includes(r.state) && (r.requester === me.name || operator))
      tell(r, "late", "#" + r.id + " " + r.sender + " \u2192 " + r.receiver + ": late (" + r.late + ")", "bad");
  }

  // -- requests -----------------------------------------------------------------------------------
  function renderRequests() {
    const body = document.querySelector("#requests tbody");
    body.replaceChildren();
    const hist = document.getElementById("history");
    hist.replaceChildren();
    for (const r of [...requests.values()].sort((a, b) => b.id - a.id)) {
      const tr = el("tr");
      tr.dataset.request = r.id;
      tr.className = "state-" + r.state;
      const cells = [String(r.id), r.sender, r.receiver, r.state + (r.returning ? " (back to sender)" : "") + (r.late ? " (late)" : ""),
                     r.robot || "-", clock(r.eta_pickup), clock(r.eta_delivery)];
      if (operator) cells.push(r.requester);
      cells.push(r.note || "");
      cells.forEach((c, i) => tr.append(el("td", c, i === cells.length - 1 ? "note" : "")));
      const td = el("td");
      if (!FINISHED.includes(r.state) && !r.returning) {
        const b = el("button", "Cancel", "cancel");
        b.addEventListener("click", () => api("POST", "/api/requests/" + r.id + "/cancel").then(put, (e) => notice(e.message, "bad")));
        td.append(b);
      }
      tr.append(td);
      body.append(tr);
      for (const h of r.history || []) hist.append(el("li", "#" + r.id + " " + clock(h.at) + " " + h.state + ": " + h.reason));
    }
    renderRobots();
  }
  function put(r) {
    const before = requests.get(r.id);
    if (before && before.updated > r.updated) {
      if (r.note && !before.note) { before.note = r.note; renderRequests(); }
      return;
    }
    if (before && !r.note) r.note = before.note;
    requests.set(r.id, r);
    changed(r, before);
    lateness(r);
    renderRequests();
  }

  // -- robots on the map ------------------------------------------------------------------------
  const frame = { minX: +svg.dataset.minX, maxY: +svg.dataset.maxY, margin: +svg.dataset.margin };
  function glyph(name) {
    let g = svg.querySelector('g.robot[data-robot="' + CSS.escape(name) + '"]');
    if (g) return g;
    g = document.createElementNS(NS, "g");
    g.setAttribute("class", "robot");
    g.dataset.robot = name;
    const body = document.createElementNS(NS, "circle");
    body.setAttribute("r", "0.17");
    const nose = document.createElementNS(NS, "line");
    nose.setAttribute("x1", "0"); nose.setAttribute("y1", "0"); nose.setAttribute("x2", "0.17"); nose.setAttribute("y2", "0");
    const label = document.createElementNS(NS, "text");
    label.setAttribute("y", "-0.27");
    label.textContent = name;
    const heading = document.createElementNS(NS, "g");
    heading.setAttribute("class", "heading");
    heading.append(body, nose);
    g.append(heading, label);   // the name stays upright: only the body turns
    document.getElementById("robots").append(g);
    return g;
  }
  function current(name) {
    for (const r of requests.values()) if (r.robot === name && !FINISHED.includes(r.state)) return r;
    return null;
  }
  function renderRobots() {
    const table = document.querySelector("#robots tbody");
    if (table) table.replaceChildren();
    for (const r of [...robots.values()].sort((a, b) => a.name.localeCompare(b.name))) {
      if (r.x !== null && r.x !== undefined) {
        const g = glyph(r.name);
        const x = r.x - frame.minX + frame.margin, y = frame.maxY - r.y + frame.margin;
        g.setAttribute("transform", "translate(" + x.toFixed(3) + " " + y.toFixed(3) + ")");
        g.firstChild.setAttribute("transform", "rotate(" + (-r.yaw * 180 / Math.PI).toFixed(1) + ")");
        g.dataset.x = r.x; g.dataset.y = r.y;
      }
      if (!table) continue;
      const job = current(r.name);
      const tr = el("tr");
      tr.dataset.robot = r.name;
      for (const c of [r.name, r.battery === null ? "-" : Math.round(r.battery * 100) + " %", r.post || "-", r.state || "-",
                       job ? "#" + job.id + " " + job.sender + " \u2192 " + job.receiver + " (" + job.state + ")" : "-"]) tr.append(el("td", c));
      table.append(tr);
    }
    const pick = document.getElementById("mind-robot");
    if (pick && pick.options.length !== robots.size) {
      const chosen = pick.value;
      pick.replaceChildren(...[...robots.keys()].sort().map((n) => { const o = el("option", n); o.value = n; return o; }));
      if (chosen) pick.value = chosen;
      showMind();
    }
  }
  function putRobots(list) {
    for (const r of list) robots.set(r.name, r);
    renderRobots();
  }
  async function showMind() {
    const pick = document.getElementById("mind-robot");
    if (!pick || !pick.value) return;
    const m = await api("GET", "/api/robots/" + encodeURIComponent(pick.value) + "/mind");
    document.getElementById("mind").textContent = m.text || "(no mind heard yet from " + m.robot + ")";
  }

  // -- choosing posts on the map --------------------------------------------------------------------
  let next = "sender";
  for (const p of svg.querySelectorAll("g.post")) {
    p.addEventListener("click", () => {
      const sel = document.getElementById(next);
      if ([...sel.options].some((o) => o.value === p.dataset.post)) sel.value = p.dataset.post;
      next = next === "sender" ? "receiver" : "sender";
      for (const q of svg.querySelectorAll("g.post")) q.classList.remove("chosen-sender", "chosen-receiver");
      for (const id of ["sender", "receiver"]) {
        const q = svg.querySelector('g.post[data-post="' + CSS.escape(document.getElementById(id).value) + '"]');
        if (q) q.classList.add("chosen-" + id);
      }
    });
  }

  document.getElementById("request-form").addEventListener("submit", async (ev) => {
    ev.preventDefault();
    if ("Notification" in window && Notification.permission === "default") Notification.requestPermission();
    const out = document.getElementById("request-result");
    try {
      const r = await api("POST", "/api/requests", {
        sender: document.getElementById("sender").value, receiver: document.getElementById("receiver").value,
        urgent: document.getElementById("urgent").checked, note: document.getElementById("note").value });
      out.textContent = "request #" + r.id + ": " + r.state;
      put(r);
    } catch (e) { out.textContent = e.message; }
  });
  const pick = document.getElementById("mind-robot");
  if (pick) pick.addEventListener("change", showMind);

  // -- live --------------------------------------------------------------------------------------
  async function reload() {
    const [rs, bots] = await Promise.all([api("GET", "/api/requests"), api("GET", "/api/robots")]);
    for (const r of rs) { const b = requests.get(r.id); requests.set(r.id, r); changed(r, b); lateness(r); }
    putRobots(bots);
    renderRequests();
  }
  const live = new EventSource("/api/events");
  live.addEventListener("hello", () => { document.body.dataset.live = "yes"; reload(); });
  live.addEventListener("request", (e) => put(JSON.parse(e.data)));
  live.addEventListener("robots", (e) => putRobots(JSON.parse(e.data)));
  live.addEventListener("mind", (e) => {
    const m = JSON.parse(e.data);
    const p = document.getElementById("mind-robot");
    if (p && p.value === m.robot) document.getElementById("mind").textContent = m.text;
  });
  live.addEventListener("error", () => { document.body.dataset.live = "no"; });
})();
