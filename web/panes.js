// The panes: up to six images of one scene side by side, each with a head that names its
// estimator and counts its samples; the one selected is the one the form edits.

import { $, state, rt, runtime, query, newPane, defaults, PANE_NAMES, PANE_COLORS } from "./state.js";
import { createDisplay } from "./display.js";
import { send, sendPane } from "./connection.js";
import { loadForm } from "./form.js";
import { layoutPanes } from "./layout.js";
import { drawAll, fit, viewExplanation } from "./view.js";
import { refreshCompareChoices } from "./compare.js";
import { attachPointer, clearInspect } from "./pointer.js";

const ESTIMATOR_WORDS = { bsdf: "DI off: BSDF sampling", nee: "DI on: light sampling" };
const SELECTION_WORDS = { uniform: "uniform lights", power: "lights by power", tree: "light tree" };
const SAMPLER_WORDS = { independent: "independent numbers", stratified: "stratified", sobol: "Sobol" };
// MIS's split of the samples, n_l : n_b (null: the scene's counts)
const split = (s) => (s.light_samples == null && s.bsdf_samples == null ? null
  : `${s.light_samples ?? 1}:${s.bsdf_samples ?? 1}`);

// the settings a title may name, each with its words and whether it means anything for s
const PHRASES = [
  ["light_selection", (s) => SELECTION_WORDS[s.light_selection], (s) => s.estimator !== "bsdf"],
  [split, (s) => `${split(s) ?? "the scene's"} light : BSDF samples`, (s) => s.estimator === "mis"],
  ["hemisphere", (s) => `${s.hemisphere} hemisphere`, () => true],
  ["sampler", (s) => SAMPLER_WORDS[s.sampler] ?? "the scene's sampler", () => true],
  ["max_depth", (s, depth) => `depth ${s.max_depth ?? depth ?? "of the scene"}`, () => true],
  ["russian_roulette", (s) => (s.russian_roulette ? "RR" : "no RR"), () => true],
  // named only where the panes differ in it (a lecture may start roulette at the first bounce)
  ["rr_depth", (s) => `RR from bounce ${s.rr_depth ?? "of the scene"}`, (s) => s.russian_roulette, "differ"],
  ["seed", (s) => `seed ${s.seed}`, () => true],
];

/** Each pane's title: its estimator (with the heuristic under MIS), then every setting that
 * is not the default or in which the panes differ; a mistake that is hidden is left out. */
export function paneTitles() {
  const panes = state.panes, all = panes.map((p) => p.settings);
  const value = (key, s) => (typeof key === "function" ? key(s) : s[key] ?? null);
  const differ = (key) => new Set(all.map((s) => value(key, s))).size > 1;
  return panes.map((pane) => {
    const s = pane.settings, depth = rt.get(pane.id)?.info?.scene_max_depth;
    if (!s.estimator) return "";           // the server has not said the defaults yet
    const parts = [ESTIMATOR_WORDS[s.estimator] ?? `MIS (${s.heuristic})`];
    for (const [key, words, applies, only] of PHRASES)
      if (applies(s) && (differ(key) || (!only && value(key, s) !== value(key, defaults)))) parts.push(words(s, depth));
    if (s.mistake && !state.mistakeHidden) parts.unshift(`WRONG (mistake ${s.mistake})`);
    return parts.join(" · ");
  });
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
  refreshCompareChoices();
  requestAnimationFrame(() => { if (state.view.fitted) fit(); drawAll(); });
}

// a render waits for a worker, or, on a full server, in line for room (it is never refused)
const waitingText = (n, room) => `waiting${room ? " for room on the server" : ""}: `
  + (n === 0 ? "next in line" : `${n} render${n === 1 ? "" : "s"} ahead`);

// a head changes with every frame: text that stays the same is left alone (no new layout)
const setText = (el, text) => { if (el.textContent !== text) el.textContent = text; };

const seconds = (t) => (t >= 100 ? t.toFixed(0) : t >= 10 ? t.toFixed(1) : t.toFixed(2));

/** The samples a pane has: for equal time, its samples and its time against the budget. */
function sppText(pane, r) {
  const spp = r.stats ? r.stats.spp : r.spp;
  if (state.sync === "time") return `${spp} spp · ${seconds(r.stats?.seconds ?? 0)} / ${state.timeBudget} s`;
  return `${spp} / ${pane.target_spp} spp`;
}

export const updateHeads = () => state.panes.forEach(updatePaneHead);

export function updatePaneHead(pane) {
  const r = rt.get(pane.id);
  if (!r || !r.dom) return;
  const i = state.panes.indexOf(pane);
  setText(r.dom.desc, paneTitles()[i] ?? "");
  r.dom.desc.classList.toggle("wrong", Boolean(pane.settings.mistake) && !state.mistakeHidden);
  setText(r.dom.spp, sppText(pane, r));
  setText(r.dom.err, r.error || "");
  setText(r.dom.note, r.info?.note || viewExplanation(pane));   // a view that does not apply, or looks empty
  const d = state.display;
  let badge = "";
  // a pane shows nothing before its render's first frame: say that it comes
  const loading = !r.error && !r.info?.note && !r.shown;
  if (r.ahead !== null && !r.error) badge = waitingText(r.ahead, r.room);
  else if (loading) badge = "starting the render…";
  else if (state.display.showReference && r.display?.layers.reference && d.component === "total") badge = "reference";
  else if (r.shown?.mode === "diff" || r.shown?.mode === "ratio") badge = r.shown.label;
  else if (d.component !== "total") badge = componentLabel();
  setText(r.dom.badge, badge);
  r.dom.badge.classList.toggle("loading", loading || (r.ahead !== null && !r.error));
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
  $("save-pane-name").textContent = PANE_NAMES[i];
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
