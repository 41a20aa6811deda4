// The instructor's panel (?instructor=1): the server's connected viewers and renders, polled.

import { $ } from "./state.js";

const INSTRUCTOR_POLL_MS = 2000;

function cellRow(cells, tag = "td") {
  const tr = document.createElement("tr");
  for (const c of cells) { const td = document.createElement(tag); td.textContent = String(c); tr.append(td); }
  return tr;
}

async function pollStatus() {
  try {
    const st = await (await fetch("/api/status", { cache: "no-store" })).json();
    $("instructor-summary").textContent = `${st.viewers.length} viewer${st.viewers.length === 1 ? "" : "s"}, `
      + `${st.renders} of ${st.max_renders} renders (${st.memory_mib.toFixed(1)} of ${st.max_memory_mib} MiB), `
      + `${st.render_threads} of ${st.workers} worker threads busy; freed ${st.freed}, connections refused ${st.refused_connections}`;
    $("instructor-viewers").tBodies[0].replaceChildren(...st.viewers.map((v) => cellRow([v.id, v.address,
      v.panes.map((p) => `${p.estimator}/${p.seed} ${p.spp}/${p.target_spp}`).join(", ") || "–", v.messages, v.refused])));
    $("instructor-renders").tBodies[0].replaceChildren(...st.jobs.map((j) => cellRow([j.id, j.label,
      `${j.width}×${j.height}`, `${j.spp}/${j.target_spp}`, j.viewers,
      j.state === "waiting" && j.in_line !== null ? `in line for room (${j.in_line} ahead)`
        : j.state === "waiting" && j.ahead !== null ? `waiting (${j.ahead} ahead)` : j.state, j.memory_mib.toFixed(2)])));
  } catch (e) {
    $("instructor-summary").textContent = `status unavailable: ${e}`;
  }
  setTimeout(pollStatus, INSTRUCTOR_POLL_MS);
}

export function startInstructorPanel() {
  $("instructor").hidden = false;
  pollStatus();
}
