// PathLab's viewer page: one WebSocket to the server, up to six panes rendering the same
// scene with their own estimator settings, tonemapped in the browser.

import { parseFrame, toFloat } from "./frames.js";
import { createDisplay } from "./display.js";
import { drawPlot, drawLegend } from "./plot.js";
import { renderInspector, drawPaths } from "./inspector.js";
import { COLORMAPS } from "./colormaps.js";
import { openClass, classLink, publisher, follow, hasKeptClass } from "./follow.js";

const $ = (id) => document.getElementById(id);
const PANE_NAMES = "ABCDEF";
const PANE_COLORS = ["#e69f00", "#56b4e9", "#009e73", "#cc79a7", "#f0e442", "#d55e00"];   // Okabe–Ito
const SCENE_TITLES = { cbox: "Cornell box", veach_mis: "Veach MIS plates", many_lights: "Many lights",
  cbox_spheres: "Cornell box with spheres" };
const HEAT_TITLES = { stderr: "standard error", relstderr: "relative standard error σ / √(x² + 0.01)",
  relerr: "relative error |x − ref| / √(ref² + 0.01)",
  flip: "HDR-FLIP against the reference: 0 alike … 1 (perceived difference)" };
const HEAT_DECADES = 3;
const query = new URLSearchParams(location.search);

const DEFAULT_SETTINGS = { estimator: "mis", heuristic: "balance", light_selection: "power", hemisphere: "cosine",
  max_depth: null, russian_roulette: true, seed: 0, bug: null };
// where a mistake means something (as renderer/settings.py refuses the rest)
const MISTAKE_NEEDS = { "double-count": (s) => s.estimator !== "bsdf", "no-selection-pdf": (s) => s.estimator !== "bsdf",
  "no-mis-weights": (s) => s.estimator === "mis", "wrong-pdf": (s) => s.hemisphere === "cosine",
  "rr-no-compensation": (s) => s.russian_roulette };
const mistakeAllowed = (bug, s) => !bug || !MISTAKE_NEEDS[bug] || MISTAKE_NEEDS[bug](s);

const PRESETS = [
  { id: "fig16.1", label: "Direct illumination at 1 / 4 / 16 spp (fig. 16.1)", scene: "cbox", sync: "none",
    panes: [["bsdf", 1], ["bsdf", 4], ["bsdf", 16], ["nee", 1], ["nee", 4], ["nee", 16]]
      .map(([estimator, spp]) => ({ settings: { estimator }, target_spp: spp })) },
  { id: "fig16.3", label: "Light / BSDF / MIS on the Veach plates (fig. 16.3)", scene: "veach_mis", sync: "spp",
    panes: ["nee", "bsdf", "mis"].map((estimator) => ({ settings: { estimator }, target_spp: 64 })) },
  { id: "heuristics", label: "Balance vs power heuristic (Veach plates)", scene: "veach_mis", sync: "spp",
    panes: ["balance", "power"].map((heuristic) => ({ settings: { estimator: "mis", heuristic }, target_spp: 64 })) },
  { id: "lights", label: "Uniform vs power light selection (many lights)", scene: "many_lights", sync: "spp",
    panes: ["uniform", "power"].map((light_selection) => ({ settings: { estimator: "nee", light_selection }, target_spp: 64 })) },
  { id: "lights-tree", label: "Uniform / power / tree light selection (many lights)", scene: "many_lights", sync: "time",
    panes: ["uniform", "power", "tree"].map((light_selection) => ({ settings: { estimator: "mis", light_selection }, target_spp: 65536 })) },
  { id: "veach-tree", label: "Uniform / power / tree light selection (Veach plates)", scene: "veach_mis", sync: "time",
    panes: ["uniform", "power", "tree"].map((light_selection) => ({ settings: { estimator: "mis", light_selection }, target_spp: 65536 })) },
  { id: "hemisphere", label: "Uniform vs cosine hemisphere, DI off", scene: "cbox", sync: "spp",
    panes: ["uniform", "cosine"].map((hemisphere) => ({ settings: { estimator: "bsdf", hemisphere }, target_spp: 64 })) },
  { id: "equal-time", label: "Direct illumination off vs on, equal time", scene: "cbox", sync: "time",
    panes: ["bsdf", "nee"].map((estimator) => ({ settings: { estimator }, target_spp: 65536 })) },
  // pane B takes the mistake chosen in the page ("Introduce a mistake"), no-cosine if none is
  { id: "mistake", label: "Spot the mistake: correct (A) vs the mistake chosen for B", scene: "cbox", sync: "spp",
    mistakeFromPage: true,
    panes: [{ settings: { estimator: "mis" }, target_spp: 256 }, { settings: { estimator: "mis", bug: "no-cosine" }, target_spp: 256 }] },
];

// -- state --------------------------------------------------------------------------------
// a pane's id is its place on the page (0 … 5), as the server knows it
const newPane = (id, from = {}) => ({ id, settings: { ...DEFAULT_SETTINGS, ...(from.settings || {}) },
  target_spp: from.target_spp ?? 64 });

const state = {
  welcome: null,
  scene: null,
  scale: 1,
  sync: "none",
  timeBudget: 10,
  panes: [newPane(0)],
  selected: 0,
  paused: false,
  display: { exposure: 0, component: "total", bounce: 1, heatmap: "none", lastHeatmap: "relstderr", heatMax: 0,
    colormap: "viridis", showReference: false },
  view: { zoom: 1, cx: 0, cy: 0, fitted: true },
  plotX: "spp",
  inspect: null,           // { pane, result }
};
const rt = new Map();      // pane id -> { gen, width, height, spp, frames, stats, history, display, dom, error, info }
const sceneSizes = {};     // scene name -> [width, height] once the server told us
let ws = null;
let reconnectDelay = 500;
let refusal = null;        // the server's connection_limit message, shown until a connection is let in
const REFUSED_RETRY_MS = 10000;

window.pathlab = { state, rt, get displayKind() { return [...rt.values()][0]?.display?.kind; } };

// -- the connection -----------------------------------------------------------------------
function connect() {
  const url = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws`;
  ws = new WebSocket(url);
  ws.binaryType = "arraybuffer";
  setConnection("connecting…", "");
  ws.onopen = () => { reconnectDelay = 500; setConnection("connected", "ok"); };
  ws.onmessage = (ev) => (typeof ev.data === "string" ? onJSON(JSON.parse(ev.data)) : onFrame(ev.data));
  ws.onclose = () => {
    for (const r of rt.values()) r.gen = -1;
    if (refusal) {      // the server let us in no further: say why, and ask again slowly
      setConnection(`refused: ${refusal} (retrying in ${REFUSED_RETRY_MS / 1000} s)`, "bad");
      setTimeout(connect, REFUSED_RETRY_MS);
      return;
    }
    setConnection("disconnected — retrying", "bad");
    setTimeout(connect, reconnectDelay);
    reconnectDelay = Math.min(reconnectDelay * 2, 5000);
  };
}

function send(msg) {
  if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(msg));
  // a page that leads a class tells it of every change of its renders
  if (lead && ["set_pane", "remove_pane", "sync", "control"].includes(msg.type)) publishClass();
}

function setConnection(text, cls) {
  const c = $("connection");
  c.textContent = text;
  c.className = `connection ${cls}`;
}

let noticeTimer = null;
function notice(text) {
  setConnection(text, "bad");
  clearTimeout(noticeTimer);
  noticeTimer = setTimeout(() => setConnection(ws && ws.readyState === WebSocket.OPEN ? "connected" : "disconnected", ws && ws.readyState === WebSocket.OPEN ? "ok" : "bad"), 6000);
}

function paneMessage(p) {
  const d = state.display;
  const component = d.component === "bounce" ? `bounce${d.bounce}` : d.component;
  const settings = { ...p.settings };
  if (settings.max_depth === null) delete settings.max_depth;
  const size = sceneSizes[state.scene];
  if (state.scale > 1 && size) {
    settings.width = Math.max(1, Math.floor(size[0] / state.scale));
    settings.height = Math.max(1, Math.floor(size[1] / state.scale));
  }
  return { type: "set_pane", pane: p.id, scene: state.scene, settings, target_spp: p.target_spp,
    view: { component, heatmap: d.heatmap }, paused: state.paused };
}

const sendPane = (p) => state.scene && send(paneMessage(p));
const sendAll = () => state.panes.forEach(sendPane);
const sendSync = () => send({ type: "sync", mode: state.sync, target_seconds: state.sync === "time" ? state.timeBudget : null });

function onJSON(msg) {
  switch (msg.type) {
    case "welcome": return onWelcome(msg);
    case "pane": return onPaneAck(msg);
    case "stats": return onStats(msg);
    case "inspect": return onInspect(msg);
    case "error": return onError(msg);
    case "queue": return onQueue(msg);
    default: return undefined;
  }
}

function onWelcome(msg) {
  state.welcome = msg;
  refusal = null;
  const names = msg.scenes.map((s) => s.name);
  if (!names.includes(state.scene)) state.scene = query.get("scene") && names.includes(query.get("scene")) ? query.get("scene") : msg.default_scene;
  const sel = $("scene");
  sel.replaceChildren(...msg.scenes.map((s) => new Option(`${SCENE_TITLES[s.name] || s.name}${s.has_reference ? "  ◆" : ""}`, s.name)));
  sel.value = state.scene;
  sel.title = "◆ = a converged reference image exists";
  $("target-spp").max = msg.limits.max_spp;
  const mistakes = msg.options.mistakes || {};
  $("bug").replaceChildren(new Option("none: the correct estimator", ""), ...Object.entries(mistakes).map(([m, rule]) => {
    const opt = new Option(m, m);
    opt.title = rule;           // the rule it breaks and what to look for
    return opt;
  }));
  const presetSel = $("preset");
  presetSel.replaceChildren(new Option("— choose a comparison —", ""),
    ...PRESETS.filter((p) => names.includes(p.scene)).map((p) => new Option(p.label, p.id)));
  sendSync();
  sendAll();
  if (classPending) applyClassState(classPending);
}

function runtime(id) {
  let r = rt.get(id);
  if (!r) { r = { gen: -1, spp: 0, frames: 0, history: [], stats: null, error: null, info: null, ahead: null }; rt.set(id, r); }
  return r;
}

function onPaneAck(msg) {
  const pane = state.panes.find((p) => p.id === msg.pane);
  if (!pane) return;
  const r = runtime(msg.pane);
  sceneSizes[msg.scene] = [msg.scene_width, msg.scene_height];
  const newSize = !r.info || r.info.width !== msg.width || r.info.height !== msg.height;
  if (r.gen !== msg.gen) {
    r.gen = msg.gen;
    r.spp = 0;
    r.history = [];
    r.stats = null;
    r.ahead = null;
    r.display?.clear();
    if (state.inspect && state.inspect.pane === msg.pane) clearInspect();
  }
  r.error = null;
  r.info = msg;
  // a reduced resolution needs the scene's size, known only now
  if (state.scale > 1 && msg.width === msg.scene_width && msg.scene_width >= state.scale) sendPane(pane);
  if (newSize) { layoutPanes(); if (state.view.fitted) requestAnimationFrame(fit); }
  if (pane.id === state.panes[state.selected]?.id) $("max-depth").placeholder = `scene: ${msg.scene_max_depth}`;
  updatePaneHead(pane);
  scheduleDraw(pane.id);
  scheduleStats();
}

function onStats(msg) {
  const r = rt.get(msg.pane);
  if (!r || msg.gen !== r.gen) return;
  if (msg.history_reset) r.history = [];
  r.history.push(...msg.history);
  r.stats = msg;
  const pane = state.panes.find((p) => p.id === msg.pane);
  if (pane) updatePaneHead(pane);
  scheduleStats();
}

function onFrame(buf) {
  const f = parseFrame(buf);
  if (!f) return;
  const r = rt.get(f.pane);
  if (!r || f.gen !== r.gen || !r.display) return;       // a stale frame of a replaced render
  r.display.setLayer(f.buffer, f);
  if (!["reference", "stderr", "flip"].includes(f.buffer)) {
    r.spp = f.spp; r.frames += 1; r.lastBuffer = f.buffer;
    if (r.ahead !== null) { r.ahead = null; const pane = state.panes.find((p) => p.id === f.pane); if (pane) updatePaneHead(pane); }
  }
  scheduleDraw(f.pane);
}

/** Before its first frame a render waits for a worker: the server says how many go first. */
function onQueue(msg) {
  const r = rt.get(msg.pane);
  if (!r || msg.gen !== r.gen || r.frames) return;
  r.ahead = msg.ahead;
  const pane = state.panes.find((p) => p.id === msg.pane);
  if (pane) updatePaneHead(pane);
  scheduleStats();
}

const waitingText = (n) => (n === 0 ? "waiting: next in line" : `waiting: ${n} render${n === 1 ? "" : "s"} ahead`);

// a refusal or a freed render shows on its pane; other refusals on the connection line
function onError(msg) {
  if (msg.code === "connection_limit") { refusal = msg.message; setConnection(`refused: ${msg.message}`, "bad"); return; }
  if (msg.pane !== undefined && (msg.code === "render_failed" || msg.code === "render_freed"
      || msg.request === "set_pane" || msg.request === "control")) {
    const r = runtime(msg.pane);
    r.error = msg.message;
    const pane = state.panes.find((p) => p.id === msg.pane);
    if (pane) updatePaneHead(pane);
  } else if (msg.request === "inspect" || msg.code?.startsWith("inspect")) {
    state.inspect = { pane: msg.pane, result: { error: msg.message } };
    renderInspector($("inspector-body"), state.inspect.result, "");
  } else {
    notice(`server: ${msg.message}`);
  }
  console.warn("server error", msg);
}

function onInspect(msg) {
  const r = rt.get(msg.pane);
  if (!r || msg.gen !== r.gen) return;
  state.inspect = { pane: msg.pane, result: msg };
  const idx = state.panes.findIndex((p) => p.id === msg.pane);
  renderInspector($("inspector-body"), msg, PANE_NAMES[idx] ?? "?");
  drawOverlays();
}

function clearInspect() {
  state.inspect = null;
  $("inspector-body").replaceChildren();
  drawOverlays();
}

// -- panes --------------------------------------------------------------------------------
function describe(s) {
  const parts = [];
  if (s.estimator === "bsdf") parts.push("DI off: BSDF sampling");
  else if (s.estimator === "nee") parts.push("DI on: light sampling");
  else parts.push(`MIS (${s.heuristic})`);
  if (s.bug) parts.unshift(`WRONG (mistake ${s.bug})`);
  if (s.estimator !== "bsdf" && s.light_selection === "uniform") parts.push("uniform lights");
  if (s.estimator !== "bsdf" && s.light_selection === "tree") parts.push("light tree");
  if (s.hemisphere === "uniform") parts.push("uniform hemisphere");
  if (s.max_depth !== null && s.max_depth !== undefined) parts.push(`depth ${s.max_depth}`);
  if (!s.russian_roulette) parts.push("no RR");
  if (s.seed) parts.push(`seed ${s.seed}`);
  return parts.join(" · ");
}

function buildPanes() {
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
    const div = document.createElement("div");
    div.className = "pane";
    div.dataset.pane = String(pane.id);
    const head = document.createElement("button");
    head.type = "button";
    head.className = "pane-head";
    head.title = "Edit this pane's settings";
    const sw = document.createElement("span");
    sw.className = "swatch";
    sw.style.background = PANE_COLORS[i];
    const name = document.createElement("span");
    name.className = "name";
    name.textContent = PANE_NAMES[i];
    const desc = document.createElement("span");
    desc.className = "desc";
    const spp = document.createElement("span");
    spp.className = "spp";
    head.append(sw, name, desc, spp);
    head.addEventListener("click", () => selectPane(i));
    const wrap = document.createElement("div");
    wrap.className = "canvas-wrap";
    const canvas = document.createElement("canvas");
    canvas.setAttribute("aria-label", `pane ${PANE_NAMES[i]} image`);
    const svg = document.createElementNS("http://www.w3.org/2000/svg", "svg");
    svg.setAttribute("aria-hidden", "true");
    const badge = document.createElement("div");
    badge.className = "pane-badge";
    const err = document.createElement("div");
    err.className = "pane-error";
    err.setAttribute("role", "alert");
    const note = document.createElement("div");
    note.className = "pane-note";
    wrap.append(canvas, svg, badge, note, err);
    div.append(head, wrap);
    host.append(div);
    const old = r.display;
    r.display = createDisplay(canvas, { allowWebGL: query.get("gl") !== "0" });
    if (old) for (const [k, layer] of Object.entries(old.layers)) r.display.setLayer(k, layer);
    r.dom = { div, head, desc, spp, wrap, canvas, svg, badge, note, err };
    attachPointer(wrap, pane);
    updatePaneHead(pane);
  });
  selectPane(Math.min(state.selected, n - 1));
  requestAnimationFrame(() => { if (state.view.fitted) fit(); drawAll(); });
}

/** Columns of the pane grid: the layout that shows the images largest. Six panes stay in
 * rows of three (the 1 / 4 / 16 spp figure: off above, on below). */
function layoutPanes() {
  const n = state.panes.length, host = $("panes");
  const [iw, ih] = imageSize() || [1, 1];
  if (NARROW.matches) return layoutNarrow(host, n, iw, ih);
  if (host.style.height) host.style.height = "";
  const W = host.clientWidth || 800, H = host.clientHeight || 600;
  let best = 1, bestZoom = -1;
  for (let cols = 1; cols <= n; cols++) {
    if (n === 6 && cols !== 3 && cols !== 6) continue;
    const rows = Math.ceil(n / cols);
    const z = Math.min(W / cols / iw, (H / rows - 26) / ih);
    if (z > bestZoom * 1.02) { bestZoom = z; best = cols; }
  }
  const cols = `repeat(${best}, minmax(0, 1fr))`;
  if (host.style.gridTemplateColumns !== cols) host.style.gridTemplateColumns = cols;
}

function updatePaneHead(pane) {
  const r = rt.get(pane.id);
  if (!r || !r.dom) return;
  r.dom.desc.textContent = describe(pane.settings);
  r.dom.desc.style.color = pane.settings.bug ? "#d55e00" : "";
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

function selectPane(i) {
  state.selected = i;
  rt.forEach((r) => r.dom?.div.classList.remove("selected"));
  const pane = state.panes[i];
  const r = rt.get(pane.id);
  r?.dom?.div.classList.add("selected");
  $("selected-pane-name").textContent = PANE_NAMES[i];
  loadForm(pane);
}

function setPaneCount(n) {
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

function applyPreset(id) {
  const preset = PRESETS.find((p) => p.id === id);
  if (!preset) return;
  for (const p of state.panes.slice(preset.panes.length)) send({ type: "remove_pane", pane: p.id });
  state.scene = preset.scene;
  $("scene").value = preset.scene;
  state.sync = preset.sync;
  $("sync").value = preset.sync;
  syncChanged();
  state.paused = false;
  state.panes = preset.panes.map((p, i) => newPane(i, p));
  state.selected = 0;
  if (preset.mistakeFromPage) {
    const s = state.panes[1].settings;
    s.bug = $("bug").value || s.bug;
    if (s.bug === "double-count") s.estimator = "nee";      // double counting is NEE's rule
    state.selected = 1;
  }
  clearInspect();
  $("pane-count").value = String(state.panes.length);
  buildPanes();
  sendSync();
  sendAll();
}

// -- the form for the selected pane -------------------------------------------------------
function loadForm(pane) {
  const s = pane.settings;
  $("direct").checked = s.estimator !== "bsdf";
  $("mis").checked = s.estimator === "mis" || (s.estimator === "bsdf" && pane.misWanted !== false);
  $("mis").disabled = s.estimator === "bsdf";
  $("heuristic").value = s.heuristic;
  $("heuristic").disabled = s.estimator !== "mis";
  $("light-selection").value = s.light_selection;
  $("light-selection").disabled = s.estimator === "bsdf";
  $("hemisphere").value = s.hemisphere;
  $("max-depth").value = s.max_depth ?? "";
  $("rr").checked = s.russian_roulette;
  $("target-spp").value = pane.target_spp;
  $("seed").value = s.seed;
  $("bug").value = s.bug ?? "";
  for (const opt of $("bug").options) opt.disabled = !mistakeAllowed(opt.value, s);
  $("bug-hint").textContent = s.bug ? state.welcome?.options.mistakes?.[s.bug] ?? "" : "the correct estimator";
  const info = rt.get(pane.id)?.info;
  $("max-depth").placeholder = info ? `scene: ${info.scene_max_depth}` : "scene";
  $("direct-hint").textContent = s.estimator === "bsdf" ? "off: plain path tracing, light found only by BSDF-sampled rays that hit it"
    : "on: a light sample at every vertex (next-event estimation)";
  $("mis-hint").textContent = s.estimator === "mis" ? "light and BSDF samples, weighted by the heuristic"
    : s.estimator === "nee" ? "off: direct light from light samples only" : "needs direct illumination";
}

function readEstimator() {
  if (!$("direct").checked) return "bsdf";
  return $("mis").checked ? "mis" : "nee";
}

function intOr(value, fallback, lo, hi) {
  const v = Number.parseInt(value, 10);
  return Number.isFinite(v) ? Math.max(lo, Math.min(hi, v)) : fallback;
}

function formChanged() {
  const pane = state.panes[state.selected];
  const s = pane.settings;
  pane.misWanted = $("mis").checked;
  s.estimator = readEstimator();
  s.heuristic = $("heuristic").value;
  s.light_selection = $("light-selection").value;
  s.hemisphere = $("hemisphere").value;
  const md = $("max-depth").value.trim();
  s.max_depth = md === "" ? null : (() => { const v = intOr(md, null, -1, 64); return v === 0 ? 1 : v; })();
  s.russian_roulette = $("rr").checked;
  s.seed = intOr($("seed").value, 0, 0, 2 ** 31 - 1);
  s.bug = $("bug").value || null;
  if (!mistakeAllowed(s.bug, s)) s.bug = null;           // e.g. no-mis-weights once MIS is off
  pane.target_spp = intOr($("target-spp").value, 64, 1, state.welcome?.limits.max_spp ?? 65536);
  state.paused = false;
  loadForm(pane);
  updatePaneHead(pane);
  sendPane(pane);
}

// -- drawing ------------------------------------------------------------------------------
const dirty = new Set();
let drawQueued = false;
function scheduleDraw(id) {
  dirty.add(id);
  if (!drawQueued) { drawQueued = true; requestAnimationFrame(flushDraw); }
}
function drawAll() { state.panes.forEach((p) => dirty.add(p.id)); flushDraw(); }

function drawParams() {
  const d = state.display;
  return { exposure: d.exposure, component: d.component === "bounce" ? `bounce${d.bounce}` : d.component,
    heatmap: d.heatmap, showReference: d.showReference, heatLo: d.heatMax - HEAT_DECADES, heatHi: d.heatMax,
    lut: COLORMAPS[d.colormap], lutName: d.colormap, view: state.view };
}

function flushDraw() {
  drawQueued = false;
  const p = drawParams();
  for (const id of dirty) {
    const r = rt.get(id);
    if (!r?.display) continue;
    // a view that does not apply (its note says why) shows nothing rather than a black image
    r.shown = r.display.draw(r.info?.note ? { ...p, component: "none", heatmap: "none", showReference: false } : p);
    const pane = state.panes.find((q) => q.id === id);
    if (pane) updatePaneHead(pane);
  }
  dirty.clear();
  drawOverlays();
}

function imageSize() {
  for (const p of state.panes) {
    const info = rt.get(p.id)?.info;
    if (info) return [info.width, info.height];
  }
  return null;
}

function fit() {
  const size = imageSize();
  const wrap = rt.get(state.panes[0].id)?.dom?.wrap;
  if (!size || !wrap) return;
  const w = wrap.clientWidth, h = wrap.clientHeight;
  if (!w || !h) return;
  state.view = { zoom: Math.min(w / size[0], h / size[1]), cx: size[0] / 2, cy: size[1] / 2, fitted: true };
  drawAll();
}

function zoomBy(factor, anchor) {
  const v = state.view;
  const z = Math.max(0.05, Math.min(64, v.zoom * factor));
  if (anchor) {
    // keep the image point under the cursor in place
    const [ix, iy, ox, oy] = anchor;
    v.cx = ix - ox / z;
    v.cy = iy - oy / z;
  }
  v.zoom = z;
  v.fitted = false;
  drawAll();
}

function toImage(wrap, ev) {
  const rect = wrap.getBoundingClientRect();
  const ox = ev.clientX - rect.left - rect.width / 2, oy = ev.clientY - rect.top - rect.height / 2;
  return [state.view.cx + ox / state.view.zoom, state.view.cy + oy / state.view.zoom, ox, oy];
}

function drawOverlays() {
  for (const pane of state.panes) {
    const r = rt.get(pane.id);
    if (!r?.dom) continue;
    const insp = state.inspect && state.inspect.pane === pane.id && !state.inspect.result.error ? state.inspect.result : null;
    const w = r.dom.wrap.clientWidth, h = r.dom.wrap.clientHeight, v = state.view;
    drawPaths(r.dom.svg, insp, ([x, y]) => [((x - v.cx) * v.zoom + w / 2).toFixed(1), ((y - v.cy) * v.zoom + h / 2).toFixed(1)]);
  }
  const d = state.display;
  const legend = $("legend");
  legend.hidden = !state.panes.some((p) => { const m = rt.get(p.id)?.shown?.mode; return m && m !== "color"; });
  if (!legend.hidden) drawLegend(legend, COLORMAPS[d.colormap], d.heatMax - HEAT_DECADES, d.heatMax, HEAT_TITLES[d.heatmap]);
  const anyRef = state.panes.some((p) => rt.get(p.id)?.display?.layers.reference);
  const hint = $("ref-hint");
  hint.hidden = !anyRef;
  hint.textContent = d.showReference ? "showing the reference" : "hold Shift to see the reference";
  hint.classList.toggle("active", d.showReference);
}

// -- statistics ---------------------------------------------------------------------------
let statsQueued = false;
function scheduleStats() {
  if (!statsQueued) { statsQueued = true; requestAnimationFrame(drawStats); }
}

const fmt = (v, digits = 3) => (v === null || v === undefined ? "–" : v >= 1e4 || v < 1e-3 ? v.toExponential(digits - 1) : v.toPrecision(digits));
const fmtRate = (v) => (!v ? "–" : v >= 1e6 ? `${(v / 1e6).toFixed(2)} M` : `${(v / 1e3).toFixed(0)} k`);

function drawStats() {
  statsQueued = false;
  const body = $("stats").tBodies[0];
  body.replaceChildren(...state.panes.map((pane, i) => {
    const r = rt.get(pane.id) || {};
    const st = r.stats;
    const tr = document.createElement("tr");
    tr.dataset.pane = String(pane.id);
    const cells = [PANE_NAMES[i], st ? `${st.spp}/${st.target_spp}` : "–", fmtRate(st?.samples_per_second),
      st?.rel_stderr != null ? `${(100 * st.rel_stderr).toPrecision(3)} %` : "–", fmt(st?.relmse),
      r.error ? "error" : st?.state ?? (r.ahead !== null ? "waiting" : "starting")];
    const classes = ["name", "spp", "rate", "relstderr", "relmse", "state"];
    cells.forEach((c, k) => {
      const td = document.createElement("td");
      td.className = classes[k] + (k === 5 ? ` state-${cells[5]}` : "");
      if (k === 0) {
        const sw = document.createElement("span");
        sw.className = "swatch";
        Object.assign(sw.style, { display: "inline-block", width: "9px", height: "9px", marginRight: "4px", background: PANE_COLORS[i] });
        td.append(sw);
      }
      td.append(c);
      tr.append(td);
    });
    return tr;
  }));
  const withData = state.panes.map((p) => rt.get(p.id)).filter((r) => r && r.history.length);
  const useRef = withData.length > 0 && withData.every((r) => r.info?.has_reference && r.history.some((h) => h[4] != null));
  const xi = state.plotX === "spp" ? 0 : 1;
  const series = state.panes.map((pane, i) => {
    const r = rt.get(pane.id);
    const pts = (r?.history || []).map((h) => [h[xi], useRef ? h[4] : h[3]]).filter(([, y]) => y != null);
    return { label: `${PANE_NAMES[i]}: ${describe(pane.settings)}, ${pane.target_spp} spp`, color: PANE_COLORS[i], points: pts };
  });
  $("plot-legend").replaceChildren(...series.filter((s) => s.points.length).map((s) => {
    const li = document.createElement("li");
    const sw = document.createElement("span");
    sw.className = "swatch";
    sw.style.background = s.color;
    li.append(sw, s.label);
    return li;
  }));
  drawPlot($("plot"), series, { xLabel: state.plotX === "spp" ? "samples per pixel" : "render time (s)",
    yLabel: useRef ? "relMSE vs reference" : "relMSE implied by the variance",
    font: presenting() ? Math.round(Math.max(14, Math.min(24, innerWidth / 80))) : 11 });
}

// -- pointer: pan, zoom, hover readout, click to inspect ------------------------------------
function attachPointer(wrap, pane) {
  let drag = null;
  const touches = new Map();         // pointer id -> [x, y] of the fingers down
  let pinch = null;                  // two fingers: { d: their distance at the start, zoom }
  const spread = () => { const [a, b] = [...touches.values()]; return Math.hypot(a[0] - b[0], a[1] - b[1]) || 1; };
  const middle = () => { const [a, b] = [...touches.values()]; return { clientX: (a[0] + b[0]) / 2, clientY: (a[1] + b[1]) / 2 }; };
  wrap.addEventListener("pointerdown", (ev) => {
    if (ev.button !== 0) return;
    try { wrap.setPointerCapture(ev.pointerId); } catch (e) { /* a pointer already gone */ }
    if (ev.pointerType === "touch") touches.set(ev.pointerId, [ev.clientX, ev.clientY]);
    if (touches.size === 2) { drag = null; pinch = { d: spread(), zoom: state.view.zoom }; return; }
    drag = { id: ev.pointerId, x: ev.clientX, y: ev.clientY, cx: state.view.cx, cy: state.view.cy, moved: false };
  });
  wrap.addEventListener("pointermove", (ev) => {
    if (touches.has(ev.pointerId)) touches.set(ev.pointerId, [ev.clientX, ev.clientY]);
    if (pinch && touches.size === 2) {
      zoomBy(pinch.zoom * spread() / pinch.d / state.view.zoom, toImage(wrap, middle()));
      return;
    }
    hover(wrap, pane, ev);
    if (!drag || drag.id !== ev.pointerId) return;
    const dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
    if (Math.abs(dx) + Math.abs(dy) > 3) { drag.moved = true; wrap.classList.add("dragging"); }
    if (drag.moved) {
      state.view.cx = drag.cx - dx / state.view.zoom;
      state.view.cy = drag.cy - dy / state.view.zoom;
      state.view.fitted = false;
      drawAll();
    }
  });
  const end = (ev) => {
    touches.delete(ev.pointerId);
    if (touches.size < 2) pinch = null;
    if (!drag || drag.id !== ev.pointerId) return;
    wrap.classList.remove("dragging");
    const clicked = !drag.moved;
    drag = null;
    if (clicked && ev.type === "pointerup") {
      const idx = state.panes.indexOf(pane);
      if (idx >= 0 && idx !== state.selected) selectPane(idx);
      if ($("inspect-on-click").checked) inspectAt(wrap, pane, ev);
    }
  };
  wrap.addEventListener("pointerup", end);
  wrap.addEventListener("pointercancel", end);
  wrap.addEventListener("pointerleave", () => { $("hover-info").textContent = ""; });
  wrap.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    zoomBy(ev.deltaY < 0 ? 1.15 : 1 / 1.15, toImage(wrap, ev));
  }, { passive: false });
}

function hover(wrap, pane, ev) {
  const [ix, iy] = toImage(wrap, ev);
  const x = Math.floor(ix), y = Math.floor(iy);
  const r = rt.get(pane.id);
  const shown = r?.shown?.a;
  const v = shown ? r.display.value(shown, x, y) : null;
  $("hover-info").textContent = v ? `${PANE_NAMES[state.panes.indexOf(pane)]} (${x}, ${y})  ${v.map((c) => c.toFixed(4)).join("  ")}` : "";
}

function inspectAt(wrap, pane, ev) {
  const r = rt.get(pane.id);
  if (!r?.info) return;
  const [ix, iy] = toImage(wrap, ev);
  const x = Math.floor(ix), y = Math.floor(iy);
  if (x < 0 || y < 0 || x >= r.info.width || y >= r.info.height) return;
  $("inspector-body").replaceChildren(Object.assign(document.createElement("p"), { className: "hint", textContent: `tracing pixel (${x}, ${y})…` }));
  send({ type: "inspect", pane: pane.id, x, y, n_paths: 4 });
}

// -- keys ---------------------------------------------------------------------------------
function setExposure(e) {
  state.display.exposure = Math.max(-10, Math.min(10, Math.round(e * 10) / 10));
  $("exposure").value = String(state.display.exposure);
  $("exposure-value").textContent = state.display.exposure.toFixed(1);
  drawAll();
}

function setShowReference(on) {
  if (state.display.showReference === on) return;
  state.display.showReference = on;
  drawAll();
}

function toggleHelp(show) {
  const help = $("help");
  help.hidden = show === undefined ? !help.hidden : !show;
  if (!help.hidden) $("help-close").focus();
}

function control(action) {
  if (action === "pause" || action === "step") state.paused = true;
  if (action === "resume") state.paused = false;
  send({ type: "control", action, pane: null });
}

function setHeatmap(h) {
  if (h !== "none") state.display.lastHeatmap = h;
  state.display.heatmap = h;
  $("heatmap").value = h;
  sendAll();
  drawAll();
}

function typing(target) {
  return target instanceof HTMLSelectElement || target instanceof HTMLTextAreaElement ||
    (target instanceof HTMLInputElement && !["checkbox", "range", "button"].includes(target.type));
}

document.addEventListener("keydown", (ev) => {
  if (ev.key === "Shift") { if (!typing(ev.target)) setShowReference(true); return; }
  if (ev.ctrlKey || ev.metaKey || ev.altKey) return;
  if (ev.key === "Escape") { toggleHelp(false); setPresenting(false); return; }
  if (typing(ev.target)) return;
  const k = ev.key;
  let handled = true;
  if (k === "e") setExposure(state.display.exposure + 0.5);
  else if (k === "E") setExposure(state.display.exposure - 0.5);
  else if (k === "f" || k === "F") fit();
  else if (k === "+" || k === "=") zoomBy(1.25);
  else if (k === "-" || k === "_") zoomBy(1 / 1.25);
  else if (k === "?") toggleHelp();
  else if (k === "r" || k === "R") { setExposure(0); fit(); }
  else if (k === "n" || k === "N") normaliseExposure();
  else if (k === "p" || k === "P") setPresenting(!presenting());
  else if (k === "ArrowRight" && presenting()) goStep(lectureStep === null ? 0 : lectureStep + 1);
  else if (k === "ArrowLeft" && presenting()) goStep(lectureStep === null ? 0 : lectureStep - 1);
  else if (k === " ") control(state.paused ? "resume" : "pause");
  else if (k === "s" || k === "S") control("step");
  else if (k === "h" || k === "H") setHeatmap(state.display.heatmap === "none" ? state.display.lastHeatmap : "none");
  else if (/^[1-6]$/.test(k) && Number(k) <= state.panes.length) selectPane(Number(k) - 1);
  else handled = false;
  if (handled) ev.preventDefault();
});
document.addEventListener("keyup", (ev) => { if (ev.key === "Shift") setShowReference(false); });
window.addEventListener("blur", () => setShowReference(false));

// -- wiring the controls ------------------------------------------------------------------
function wire() {
  for (const id of ["direct", "mis", "heuristic", "light-selection", "hemisphere", "max-depth", "rr", "target-spp", "seed", "bug"])
    $(id).addEventListener("change", formChanged);
  $("scene").addEventListener("change", () => {
    state.scene = $("scene").value;
    state.paused = false;
    clearInspect();
    state.view.fitted = true;
    sendAll();
  });
  $("resolution").addEventListener("change", () => { state.scale = Number($("resolution").value); state.view.fitted = true; sendAll(); });
  $("pane-count").addEventListener("change", () => setPaneCount(Number($("pane-count").value)));
  $("preset").addEventListener("change", () => { applyPreset($("preset").value); $("preset").value = ""; });
  $("sync").addEventListener("change", () => {
    state.sync = $("sync").value;
    syncChanged();
    sendSync();
  });
  $("time-budget").addEventListener("change", () => {
    const v = Number($("time-budget").value);
    state.timeBudget = Number.isFinite(v) && v > 0 ? Math.min(v, 3600) : 10;
    sendSync();
  });
  for (const action of ["pause", "resume", "step", "reset"]) $(action).addEventListener("click", () => control(action));
  $("exposure").addEventListener("input", () => setExposure(Number($("exposure").value)));
  $("component").addEventListener("change", () => {
    state.display.component = $("component").value;
    const bounce = state.display.component === "bounce";
    $("bounce-row").hidden = !bounce;
    $("bounce-hint").hidden = !bounce;
    updateBounceHint();
    sendAll();
    drawAll();
  });
  $("bounce").addEventListener("input", () => {
    state.display.bounce = Number($("bounce").value);
    updateBounceHint();
  });
  $("bounce").addEventListener("change", () => { sendAll(); drawAll(); });
  $("heatmap").addEventListener("change", () => setHeatmap($("heatmap").value));
  $("heat-max").addEventListener("input", () => {
    state.display.heatMax = Number($("heat-max").value);
    $("heat-max-value").textContent = String(state.display.heatMax);
    drawAll();
  });
  $("colormap").addEventListener("change", () => { state.display.colormap = $("colormap").value; drawAll(); });
  $("plot-x").addEventListener("change", () => { state.plotX = $("plot-x").value; scheduleStats(); });
  $("help-button").addEventListener("click", () => toggleHelp());
  $("help-close").addEventListener("click", () => toggleHelp(false));
  $("help").addEventListener("click", (ev) => { if (ev.target === $("help")) toggleHelp(false); });
  new ResizeObserver(() => { layoutPanes(); if (state.view.fitted) fit(); else drawAll(); scheduleStats(); }).observe($("panes"));
}

/** Equal-time comparisons read best against render time. */
function syncChanged() {
  $("time-row").hidden = state.sync !== "time";
  if (state.sync === "time") { state.plotX = "seconds"; $("plot-x").value = "seconds"; scheduleStats(); }
}

function updateBounceHint() {
  const k = state.display.bounce;
  $("bounce-value").textContent = String(k);
  $("bounce-hint").textContent = k === 0 ? "bounce 0: emission seen directly (paths of one segment)"
    : k === 1 ? "bounce 1: direct light (paths of two segments)"
      : `bounce ${k}: light that arrives after ${k} reflections (paths of ${k + 1} segments)`;
}

// -- the instructor's panel (?instructor=1): the server's connected viewers and renders ---------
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
      j.state === "waiting" && j.ahead !== null ? `waiting (${j.ahead} ahead)` : j.state, j.memory_mib.toFixed(2)])));
  } catch (e) {
    $("instructor-summary").textContent = `status unavailable: ${e}`;
  }
  setTimeout(pollStatus, INSTRUCTOR_POLL_MS);
}

// -- screens: presentation mode and the lecture, narrow screens, a class that follows -------
const NARROW = matchMedia("(max-width: 700px)");
// what a follower keeps its own: how it looks at the instructor's renders
const OWN_CONTROLS = new Set(["exposure", "component", "bounce", "heatmap", "heat-max", "colormap", "inspect-on-click"]);
let lecture = null;        // { title, steps } from /api/lecture
let lectureStep = null;    // the index of the step shown, or null
let lead = null;           // publish(state) while this page leads a class
let following = null;      // { id, stop } while this page follows a class
let followId = null;       // the class of the link this page was opened with
let classPending = null;   // a class state received before the server's welcome

const presenting = () => document.body.classList.contains("presenting");

function setPresenting(on) {
  if (on === presenting()) return;
  document.body.classList.toggle("presenting", on);
  $("present").setAttribute("aria-pressed", String(on));
  updateLectureBar();
  scheduleStats();         // the plot's type grows or shrinks with it
}

/** Narrow screens: the images at the page's full width (stacked; four in two columns, six in
 * rows of three), the pane grid as tall as they need. */
function layoutNarrow(host, n, iw, ih) {
  const cols = n <= 3 ? 1 : n === 4 ? 2 : 3;
  const rows = Math.ceil(n / cols);
  const W = host.clientWidth || window.innerWidth;
  const cell = (W - 8 - 4 * (cols - 1)) / cols;             // .panes: 4 px padding and gaps
  const height = rows * (cell * ih / iw + 28) + 4 * (rows - 1) + 8;
  const template = `repeat(${cols}, minmax(0, 1fr))`;
  if (host.style.gridTemplateColumns !== template) host.style.gridTemplateColumns = template;
  if (host.style.height !== `${Math.ceil(height)}px`) host.style.height = `${Math.ceil(height)}px`;
}

/** The sections of the controls and the statistics fold on narrow screens (statistics and
 * the inspector open, the rest folded at first); on wider ones they are always open. */
function setupFolding() {
  const sections = [...document.querySelectorAll(".controls > fieldset, .sidebar > section")];
  const head = (sec) => sec.querySelector(":scope > legend, :scope > h2");
  const setFolded = (sec, folded) => {
    sec.classList.toggle("folded", folded);
    head(sec).setAttribute("aria-expanded", String(!folded));
  };
  for (const sec of sections) {
    sec.classList.add("foldable");
    const h = head(sec);
    h.addEventListener("click", (ev) => {
      if (NARROW.matches && !ev.target.closest("select, input, button")) setFolded(sec, !sec.classList.contains("folded"));
    });
    h.addEventListener("keydown", (ev) => {
      if (!NARROW.matches || ev.target !== h || (ev.key !== "Enter" && ev.key !== " ")) return;
      ev.preventDefault();
      ev.stopPropagation();
      setFolded(sec, !sec.classList.contains("folded"));
    });
  }
  const apply = () => {
    for (const sec of sections) {
      const h = head(sec);
      if (NARROW.matches) {
        h.tabIndex = 0;
        h.setAttribute("role", "button");
        setFolded(sec, sec.id !== "stats-section" && sec.id !== "inspector");
      } else {
        for (const a of ["tabindex", "role", "aria-expanded"]) h.removeAttribute(a);
        sec.classList.remove("folded");
      }
    }
  };
  NARROW.addEventListener("change", () => { apply(); layoutPanes(); });
  apply();
}

/** N: the exposure that maps the 99th percentile of the selected pane's image to white (tev
 * normalises to the maximum, which one firefly of a Monte Carlo image would darken). */
function normaliseExposure() {
  const r = rt.get(state.panes[state.selected]?.id);
  const layer = r?.display?.layers[r.shown?.mode === "color" ? r.shown.a : "mean"];
  if (!layer) return;
  const f = toFloat(layer), c = layer.channels, n = f.length / c;
  const peak = new Float32Array(n);
  for (let i = 0; i < n; i++) {
    let m = 0;
    for (let k = 0; k < c; k++) m = Math.max(m, f[i * c + k]);
    peak[i] = m;
  }
  peak.sort();             // NaNs last
  const p = peak[Math.min(n - 1, Math.floor(0.99 * n))];
  if (p > 0 && Number.isFinite(p)) setExposure(-Math.log2(p));
}

/** A comparison set up whole: a lecture step, or the state of the class followed. Panes of the
 * same count keep their canvases; a new scene or resolution is fitted afresh. */
function showSetup(setup) {
  const names = state.welcome?.scenes.map((s) => s.name) || [];
  if (!names.includes(setup.scene)) { notice(`this server has no scene ${setup.scene}`); return; }
  const scale = setup.scale ?? state.scale;
  const newImage = setup.scene !== state.scene || scale !== state.scale;
  const maxSpp = state.welcome.limits.max_spp;
  const panes = setup.panes.map((p, i) => newPane(i, { settings: p.settings, target_spp: Math.min(p.target_spp ?? 64, maxSpp) }));
  for (const p of state.panes.slice(panes.length)) send({ type: "remove_pane", pane: p.id });
  const rebuild = panes.length !== state.panes.length;
  state.scene = setup.scene;
  $("scene").value = setup.scene;
  state.scale = scale;
  $("resolution").value = String(scale);
  const wasTime = state.sync === "time";
  state.sync = setup.sync || "none";
  $("sync").value = state.sync;
  if (wasTime && state.sync !== "time") { state.plotX = "spp"; $("plot-x").value = "spp"; }
  if (setup.seconds) { state.timeBudget = setup.seconds; $("time-budget").value = String(setup.seconds); }
  syncChanged();
  state.paused = Boolean(setup.paused);
  state.panes = panes;
  if (state.selected >= panes.length) state.selected = 0;
  if (newImage) { clearInspect(); state.view.fitted = true; }
  $("pane-count").value = String(panes.length);
  if (rebuild) buildPanes();
  else { panes.forEach(updatePaneHead); selectPane(state.selected); }
  sendSync();
  sendAll();
}

async function loadLecture() {
  try {
    const res = await fetch("/api/lecture", { cache: "no-store" });
    lecture = res.ok ? await res.json() : null;
  } catch (e) {
    lecture = null;
  }
  updateLectureBar();
}

function goStep(i) {
  if (!lecture?.steps.length || !state.welcome) return;
  i = Math.max(0, Math.min(lecture.steps.length - 1, i));
  if (following) stopFollowing("you stepped through the lecture");
  lectureStep = i;
  showSetup(lecture.steps[i]);
  updateLectureBar();
}

function updateLectureBar() {
  const n = lecture?.steps.length || 0;
  $("lecture-step").textContent = !n ? "no lecture on this server"
    : lectureStep === null ? `${lecture.title} — → starts (${n} steps)`
      : `${lectureStep + 1} / ${n} · ${lecture.steps[lectureStep]?.title ?? ""}`;
  $("lecture-prev").disabled = !n || lectureStep === null || lectureStep === 0;
  $("lecture-next").disabled = !n || lectureStep === n - 1;
}

// the part of the page a class shares (server/follow.py ClassState)
function classState() {
  return { scene: state.scene, scale: state.scale, sync: state.sync,
    seconds: state.sync === "time" ? state.timeBudget : undefined,
    panes: state.panes.map((p) => ({ settings: Object.fromEntries(Object.entries(p.settings).filter(([, v]) => v !== null)),
      target_spp: p.target_spp })),
    step: lectureStep ?? undefined, paused: state.paused };
}

function publishClass() {
  if (lead && state.scene) lead(classState());
}

async function startLeading() {
  try {
    const cls = await openClass();
    lead = publisher(cls, (text, ended) => {
      notice(text);
      if (ended) { lead = null; $("class-box").hidden = true; $("class-link").hidden = false; }
    });
    const link = classLink(cls.id);
    $("class-url").value = link;
    $("class-box").hidden = false;
    $("class-link").hidden = true;
    navigator.clipboard?.writeText(link).catch(() => {});
    publishClass();
  } catch (e) {
    notice(`no class link: ${e.message || e}`);
  }
}

function applyClassState(msg) {
  if (!following) return;
  if (!state.welcome) { classPending = msg; return; }
  classPending = null;
  if (msg.step !== undefined) lectureStep = msg.step;
  showSetup(msg);
  updateLectureBar();
}

function setFollowStatus(text, ok) {
  $("follow-status").textContent = text;
  $("follow-bar").classList.toggle("off", !ok);
}

function startFollowing(id) {
  following = { id, stop: follow(id, applyClassState, setFollowStatus) };
  $("follow-bar").hidden = false;
  $("follow-toggle").textContent = "Leave";
  $("follow-toggle").title = "Leave follow mode and experiment on your own";
  $("class-link").hidden = true;
}

function stopFollowing(reason) {
  if (!following) return;
  following.stop();
  following = null;
  setFollowStatus(reason ? `on your own: ${reason}` : "on your own", false);
  $("follow-toggle").textContent = "Follow again";
  $("follow-toggle").title = "Show the instructor's page again";
}

function wireScreens() {
  $("present").addEventListener("click", () => setPresenting(!presenting()));
  $("present-exit").addEventListener("click", () => setPresenting(false));
  $("lecture-prev").addEventListener("click", () => goStep((lectureStep ?? 1) - 1));
  $("lecture-next").addEventListener("click", () => goStep(lectureStep === null ? 0 : lectureStep + 1));
  $("class-link").addEventListener("click", startLeading);
  $("class-url").addEventListener("focus", () => $("class-url").select());
  $("follow-toggle").addEventListener("click", () => (following ? stopFollowing() : startFollowing(followId)));
  // a follower who changes what is rendered goes on alone (its own listeners ran first)
  document.querySelector("aside.controls").addEventListener("change", (ev) => {
    if (following && !OWN_CONTROLS.has(ev.target.id)) stopFollowing("you changed a setting");
  });
  setupFolding();
  loadLecture();
  followId = query.get("follow");
  if (followId) startFollowing(followId);
  else if (hasKeptClass()) startLeading();
}

window.pathlab.screens = { step: () => lectureStep, following: () => Boolean(following), lecture: () => lecture,
  leading: () => Boolean(lead) };

if (query.get("instructor") === "1") { $("instructor").hidden = false; pollStatus(); }
if (["2", "4"].includes(query.get("scale"))) { state.scale = Number(query.get("scale")); $("resolution").value = query.get("scale"); }
wire();
wireScreens();
buildPanes();
connect();
