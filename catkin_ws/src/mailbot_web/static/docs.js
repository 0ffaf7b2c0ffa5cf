// The API's endpoints from its OpenAPI description (no CDN: this server serves everything).
"use strict";
fetch("/api/openapi.json", { credentials: "same-origin" }).then((r) => r.json()).then((spec) => {
  const body = document.querySelector("#endpoints tbody");
  for (const [path, ops] of Object.entries(spec.paths)) {
    for (const [method, op] of Object.entries(ops)) {
      const tr = document.createElement("tr");
      for (const c of [method.toUpperCase(), path, op.summary || ""]) {
        const td = document.createElement("td");
        td.textContent = c;
        tr.append(td);
      }
      body.append(tr);
    }
  }
});
