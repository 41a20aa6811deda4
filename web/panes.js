// The panes: up to six images of one scene side by side, each with a head that names its
// estimator and counts its samples; the one selected is the one the form edits.

import { $, state, rt, runtime, query, newPane, PANE_NAMES, PANE_COLORS } from "./state.js";
import { createDisplay } from "./display.js";
import { send, sendPane } from "./connection.js";
import { loadForm } from "./form.js";
import { layoutPanes } from "./layout.js";
import { drawAll, fit } from "./view.js";
import { attachPointer, clearInspect } from "./pointer.js";

/** A pane's settings in a few words. */
export function describe(s) {
  if (!s.estimator) return "";             // the server has not said the defaults yet
  const parts = [];
  if (s.estimator === "bsdf") parts.push("DI off: BSDF sampling");
  else if (s.estimator === "nee") parts.push("DI on: light sampling");
  else parts.push(`MIS (${s.heuristic})`);
  if (s.mistake) parts.unshift(`WRONG (mistake ${s.mistake})`);
  if (s.estimator !== "bsdf" && s.light_selection === "uniform") parts.push("uniform lights");
  if (s.estimator !== "bsdf" && s.light_selection === "tree") parts.push("light tree");
  if (s.hemisphere === "uniform") parts.push("uniform hemisphere");
  if (s.max_depth !== null && s.max_depth !== undefined) parts.push(`depth ${s.max_depth}`);
  if (!s.russian_roulette) parts.push("no RR");
  if (s.seed) parts.push(`seed ${s.seed}`);
  return parts.join(" · ");
}

const span = (className) => Object.assign(document.createElement("span"), { className });
const div = (className) => Object.assign(document.createElement("div"), { className });

/** The panes' elements afresh (a pane's display keeps the layers it had). */
export function buildPanes() {
  const host = $("panes");
  for (const r of rt.values()) {
    const gl = r.display?.gl;
    if (gl) gl.getExtension("WEBGL_lose_context")?.loseContext();
  }
  const keep = new Set(state.panes.map((p) => p.id));
  for (const id of [...rt.keys()]) if (!keep.has(id)) rt.delete(id);
  host.replaceChildren();
  const n = state.panes.length;
  layoutPanes();
  state.panes.forEach((pane, i) => {
    const r = runtime(pane.id);
    const box = div("pane");
    box.dataset.pane = String(pane.id);
    const head = document.createElement("button");
    head.type = "button";
    head.className = "pane-head";
    head.title = "Edit this pane's settings";
    const sw = span("swatch");
    sw.style.background = PANE_COLORS[i];
    const name = span("name");
    name.textContent = PANE_NAMES[i];
    const desc = span("desc"), spp = span("spp");
    head.append(sw, name, desc, spp);
    head.addEventListener("click", () => selectPane(i));
    const wrap = div("canvas-wrap");
    const canvas = document.createElement("canvas");
    canvas.setAttribute("aria-label", `pane ${PANE_NAMES[i]} image`);
    const svg = document.createElementNS("http://www.w3.org/2000/svg", "svg");
    svg.setAttribute("aria-hidden", "true");
    const badge = div("pane-badge"), err = div("pane-error"), note = div("pane-note");
    err.setAttribute("role", "alert");
    wrap.append(canvas, svg, badge, note, err);
    box.append(head, wrap);
    host.append(box);
    const old = r.display;
    r.display = createDisplay(canvas, { allowWebGL: query.get("gl") !== "0" });
    if (old) for (const [k, layer] of Object.entries(old.layers)) r.display.setLayer(k, layer);
    r.dom = { div: box, head, desc, spp, wrap, canvas, svg, badge, note, err };
    attachPointer(wrap, pane);
    updatePaneHead(pane);
  });
  selectPane(Math.min(state.selected, n - 1));
  requestAnimationFrame(() => { if (state.view.fitted) fit(); drawAll(); });
}

const waitingText = (n) => (n === 0 ? "waiting: next in line" : `waiting: ${n} render${n === 1 ? "" : "s"} ahead`);

export function updatePaneHead(pane) {
  const r = rt.get(pane.id);
  if (!r || !r.dom) return;
  r.dom.desc.textContent = describe(pane.settings);
  r.dom.desc.style.color = pane.settings.mistake ? "#d55e00" : "";
  const st = r.stats;
  r.dom.spp.textContent = `${st ? st.spp : r.spp} / ${pane.target_spp} spp`;
  r.dom.err.textContent = r.error || "";
  r.dom.note.textContent = r.info?.note || "";          // a view that does not apply to this pane
  const d = state.display;
  let badge = "";
  if (r.ahead !== null && !r.error) badge = waitingText(r.ahead);
  else if (state.display.showReference && r.display?.layers.reference && d.component === "total") badge = "reference";
  else if (d.component !== "total") badge = componentLabel();
  r.dom.badge.textContent = badge;
}

function componentLabel() {
  const d = state.display;
  if (d.component === "bounce") return `bounce ${d.bounce}: paths of ${d.bounce + 1} segment${d.bounce ? "s" : ""}`;
  return $("component").selectedOptions[0]?.textContent || d.component;
}

export function selectPane(i) {
  state.selected = i;
  rt.forEach((r) => r.dom?.div.classList.remove("selected"));
  const pane = state.panes[i];
  const r = rt.get(pane.id);
  r?.dom?.div.classList.add("selected");
  $("selected-pane-name").textContent = PANE_NAMES[i];
  loadForm(pane);
}

export function setPaneCount(n) {
  n = Math.max(1, Math.min(n, state.welcome?.limits.max_panes ?? 6));
  const added = [];
  while (state.panes.length < n) {
    const src = state.panes[state.panes.length - 1];
    added.push(newPane(state.panes.length, src));
    state.panes.push(added[added.length - 1]);
  }
  while (state.panes.length > n) {
    const p = state.panes.pop();
    send({ type: "remove_pane", pane: p.id });
    if (state.inspect?.pane === p.id) clearInspect();
  }
  buildPanes();
  added.forEach(sendPane);
  $("pane-count").value = String(n);
}
