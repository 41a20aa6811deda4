// What the panes show and how: the view (zoom and pan, shared by all panes), the exposure,
// the part of the light shown, the heatmaps, the comparisons and their colour scale, and the
// drawing itself.

import { $, state, rt, selectedPane, paneById, PANE_NAMES } from "./state.js";
import { toFloat } from "./frames.js";
import { decadeTicks, drawLegend } from "./plot.js";
import { drawPaths } from "./inspector.js";
import { COLORMAPS, DIVERGING } from "./colormaps.js";
import { comparedWith, compareParams, compareReadout, compareScale, wireCompare } from "./compare.js";
import { sendAll } from "./connection.js";
import { updatePaneHead } from "./panes.js";
import { imageSize, layoutPanes } from "./layout.js";
import { scheduleStats } from "./stats.js";

const HEAT_TITLES = { stderr: "standard error", relstderr: "relative standard error σ / √(x² + 0.01)",
  relerr: "relative error |x − ref| / √(ref² + 0.01)",
  flip: "HDR-FLIP against the reference: 0 alike … 1 (perceived difference)" };
const HEAT_DECADES = 3;
const WEIGHT_TITLE = (s) => `MIS weight w_${s.toLowerCase()}: the ${s} samples' share of the light here `
  + `(${s} part ÷ both parts); w_light + w_bsdf = 1, with each pane's split n_l : n_b in the weights `
  + `(w_i = c_i p_i / Σ c_j p_j, c_i = n_i / Σ n_j)`;
// a pane's split of MIS's samples, as the readout names it
const splitWords = (s) => (s.light_samples == null && s.bsdf_samples == null ? ""
  : `  (split ${s.light_samples ?? 1}:${s.bsdf_samples ?? 1})`);
const mean3 = (v) => (v[0] + v[1] + v[2]) / 3;

/** What a pane's image means where the view is right but looks empty (shown in the pane). */
export function viewExplanation(pane) {
  const s = pane.settings;
  const late = lateView(pane);
  if (late) return late;
  if (state.display.component === "strategy_bsdf" && s.estimator === "nee") {
    return "With MIS off, direct light comes from light samples alone: a BSDF-sampled ray that hits a "
      + "light adds nothing (light sampling counted it), so this part is black, but for lights seen "
      + "through mirrors and glass.";
  }
  if (state.display.component === "strategy_bsdf" && s.estimator === "mis" && s.bsdf_samples === 0) {
    return "The split 1:0 takes no BSDF samples for direct light: this part is black, but for lights "
      + "seen through mirrors and glass.";
  }
  if (state.display.component === "strategy_light" && s.estimator === "mis" && s.light_samples === 0) {
    return "The split 0:1 takes no light samples: this part is black, but for point, spot and "
      + "directional lights, which no BSDF sample can find.";
  }
  return "";
}

// -- drawing ------------------------------------------------------------------------------
const dirty = new Set();
let drawQueued = false;
/** A view whose buffers began after the render's first pass (the server holds a view's
 * buffers once it is shown, and traces the passes before again for it), or that waits for
 * room on the server: say how many passes it holds of the image's. */
function lateView(pane) {
  const st = rt.get(pane.id)?.stats;
  const c = state.display.component;
  if (!st || c === "total") return "";
  const layers = c.startsWith("weight_") ? ["strategy_light", "strategy_bsdf"] : [c];
  if (st.no_room && layers.some((l) => st.no_room.includes(l))) {
    return "The server has no room for this view's buffers now: it begins when another render ends or goes idle.";
  }
  const held = layers.map((l) => st.layer_spp?.[l]).filter((n) => n !== undefined);
  if (!held.length) return "";
  return `This view began at a later pass: it is catching up on the passes before, ${Math.min(...held)} of ${st.spp} so far.`;
}

export function scheduleDraw(id) {
  dirty.add(id);
  // the panes compared with a pane change with it
  if (comparedWith()?.id === id) state.panes.forEach((p) => dirty.add(p.id));
  if (!drawQueued) { drawQueued = true; requestAnimationFrame(flushDraw); }
}
export function drawAll() { state.panes.forEach((p) => dirty.add(p.id)); flushDraw(); }

export function drawParams() {
  const d = state.display;
  return { exposure: d.exposure, component: d.component === "bounce" ? `bounce${d.bounce}` : d.component,
    heatmap: d.heatmap, showReference: d.showReference, heatLo: d.heatMax - HEAT_DECADES, heatHi: d.heatMax,
    lut: COLORMAPS[d.colormap], lutName: d.colormap, divergingLut: DIVERGING, view: state.view };
}

function flushDraw() {
  drawQueued = false;
  const p = drawParams();
  for (const id of dirty) {
    const r = rt.get(id);
    if (!r?.display) continue;
    const pane = paneById(id);
    // a view that does not apply (its note says why) shows nothing rather than a black image
    const compare = pane && !r.info?.note ? compareParams(pane, p.component === "total" ? "mean" : p.component) : null;
    r.shown = r.display.draw(r.info?.note ? { ...p, component: "none", heatmap: "none", showReference: false } : { ...p, compare });
    if (r.shown && compare && r.shown.b === "compare") r.shown.label = compare.label;
    if (pane) updatePaneHead(pane);
  }
  dirty.clear();
  drawOverlays();
}

/** The paths of the pixel inspected over its pane, the heatmap's scale, the reference hint. */
export function drawOverlays() {
  for (const pane of state.panes) {
    const r = rt.get(pane.id);
    if (!r?.dom) continue;
    const insp = state.inspect && state.inspect.pane === pane.id && !state.inspect.result.error ? state.inspect.result : null;
    const w = r.dom.wrap.clientWidth, h = r.dom.wrap.clientHeight, v = state.view;
    drawPaths(r.dom.svg, insp, ([x, y]) => [((x - v.cx) * v.zoom + w / 2).toFixed(1), ((y - v.cy) * v.zoom + h / 2).toFixed(1)]);
  }
  drawScale();
  const d = state.display;
  const anyRef = state.panes.some((p) => rt.get(p.id)?.display?.layers.reference);
  const hint = $("ref-hint");
  hint.hidden = !anyRef || TOUCH.matches;
  $("ref-hold").hidden = !anyRef || !TOUCH.matches;
  hint.textContent = d.showReference ? "showing the reference" : "hold Shift to see the reference";
  hint.classList.toggle("active", d.showReference);
}

/** The colour scale of what the panes show in false colour: a comparison, an MIS weight or a
 * heatmap (in that order, when panes show several). */
function drawScale() {
  const d = state.display, modes = new Set(state.panes.map((p) => rt.get(p.id)?.shown?.mode));
  const legend = $("legend"), title = $("legend-title");
  let scale = null;
  if (modes.has("diff") || modes.has("ratio")) scale = { lut: DIVERGING, ...compareScale() };
  else if (modes.has("share")) {
    scale = { lut: COLORMAPS[d.colormap], ticks: [0, 0.25, 0.5, 0.75, 1].map((t) => [t, String(t)]),
      title: WEIGHT_TITLE(d.component === "weight_light" ? "light" : "BSDF") };
  } else if ([...modes].some((m) => m && m !== "color")) {
    scale = { lut: COLORMAPS[d.colormap], ticks: decadeTicks(d.heatMax - HEAT_DECADES, d.heatMax), title: HEAT_TITLES[d.heatmap] };
  }
  legend.hidden = title.hidden = !scale;
  legend.closest(".viewbar").classList.toggle("scale", Boolean(scale));
  if (!scale) return;
  drawLegend(legend, scale.lut, scale.ticks);
  title.textContent = scale.title;
}

/** The hover readout of pixel (x, y) of a pane: its values, and for an MIS weight both
 * weights and their sum, for a comparison both panes' values. */
export function readout(pane, x, y) {
  const r = rt.get(pane.id), shown = r?.shown;
  if (!shown) return "";
  const name = PANE_NAMES[state.panes.indexOf(pane)];
  if (shown.mode === "diff" || shown.mode === "ratio") return `${name} ${compareReadout(pane, shown, x, y)}`;
  const v = r.display.value(shown.a, x, y);
  if (!v) return "";
  if (shown.mode === "share") {
    const l = mean3(r.display.value("strategy_light", x, y)), b = mean3(r.display.value("strategy_bsdf", x, y));
    if (l + b <= 0) return `${name} (${x}, ${y})  no light from light or BSDF samples`;
    const wl = l / (l + b);
    return `${name} (${x}, ${y})  w_light ${wl.toFixed(3)} + w_bsdf ${(1 - wl).toFixed(3)} = 1${splitWords(pane.settings)}`;
  }
  return `${name} (${x}, ${y})  ${v.map((c) => c.toFixed(4)).join("  ")}`;
}

// -- zoom and pan -------------------------------------------------------------------------
export function fit() {
  const size = imageSize();
  const wrap = rt.get(state.panes[0].id)?.dom?.wrap;
  if (!size || !wrap) return;
  const w = wrap.clientWidth, h = wrap.clientHeight;
  if (!w || !h) return;
  state.view = { zoom: Math.min(w / size[0], h / size[1]), cx: size[0] / 2, cy: size[1] / 2, fitted: true };
  drawAll();
}

export function zoomBy(factor, anchor) {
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

/** Image coordinates of a pointer event over a pane, and its offset from the pane's centre. */
export function toImage(wrap, ev) {
  const rect = wrap.getBoundingClientRect();
  const ox = ev.clientX - rect.left - rect.width / 2, oy = ev.clientY - rect.top - rect.height / 2;
  return [state.view.cx + ox / state.view.zoom, state.view.cy + oy / state.view.zoom, ox, oy];
}

export function panTo(cx, cy) {
  state.view.cx = cx;
  state.view.cy = cy;
  state.view.fitted = false;
  drawAll();
}

// -- exposure, reference, heatmap -----------------------------------------------------------
export function setExposure(e) {
  state.display.exposure = Math.max(-10, Math.min(10, Math.round(e * 10) / 10));
  $("exposure").value = String(state.display.exposure);
  $("exposure-value").textContent = state.display.exposure.toFixed(1);
  drawAll();
}

/** N: the exposure that maps the 99th percentile of the selected pane's image to white (tev
 * normalises to the maximum, which one firefly of a Monte Carlo image would darken). */
export function normaliseExposure() {
  const r = rt.get(selectedPane()?.id);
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

export function setShowReference(on) {
  if (state.display.showReference === on) return;
  state.display.showReference = on;
  $("ref-hold").classList.toggle("active", on);
  drawAll();
}

// touch screens have no Shift: a button shows the reference while it is held
const TOUCH = matchMedia("(pointer: coarse)");

function wireReferenceButton() {
  const hold = $("ref-hold");
  hold.addEventListener("pointerdown", (ev) => {
    ev.preventDefault();
    try { hold.setPointerCapture(ev.pointerId); } catch (e) { /* a pointer already gone */ }
    setShowReference(true);
  });
  for (const type of ["pointerup", "pointercancel", "lostpointercapture"]) hold.addEventListener(type, () => setShowReference(false));
  hold.addEventListener("contextmenu", (ev) => ev.preventDefault());      // a long press is not a menu
}

export function setHeatmap(h) {
  if (h !== "none") state.display.lastHeatmap = h;
  state.display.heatmap = h;
  $("heatmap").value = h;
  sendAll();
  drawAll();
}

export const toggleHeatmap = () => setHeatmap(state.display.heatmap === "none" ? state.display.lastHeatmap : "none");

function updateBounceHint() {
  const k = state.display.bounce;
  $("bounce-value").textContent = String(k);
  $("bounce-hint").textContent = k === 0 ? "bounce 0: emission seen directly (paths of one segment)"
    : k === 1 ? "bounce 1: direct light (paths of two segments)"
      : `bounce ${k}: light that arrives after ${k} reflections (paths of ${k + 1} segments)`;
}

export function wireView() {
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
  wireCompare(drawAll);
  wireReferenceButton();
  new ResizeObserver(() => { layoutPanes(); if (state.view.fitted) fit(); else drawAll(); scheduleStats(); }).observe($("panes"));
}
