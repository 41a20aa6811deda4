// The scene's parameters: the <default>s of its file (renderer/scene/parameters.py), a slider
// for each number whose range the scene declares, a colour picker for a colour, a text field
// for the rest. Dragging renders a low-resolution preview of every pane; letting go renders
// progressively again (the server checks each value against its range).

import { $, state } from "./state.js";
import { sendAll } from "./connection.js";

const STILL_MS = 250;               // no change for this long: the preview gives way to the render
let still = null, lastSent = 0, pending = null;

/** The parameters the current scene declares (from the server's welcome). */
export const sceneParameters = () => state.welcome?.scenes.find((s) => s.name === state.scene)?.parameters ?? [];

// a slider's position (0 … 1000) and the value it stands for, along the logarithm where declared
const STEPS = 1000;
const toValue = (p, t) => (p.log ? p.minimum * (p.maximum / p.minimum) ** (t / STEPS) : p.minimum + (p.maximum - p.minimum) * t / STEPS);
const toSlider = (p, v) => Math.round(STEPS * (p.log ? Math.log(v / p.minimum) / Math.log(p.maximum / p.minimum) : (v - p.minimum) / (p.maximum - p.minimum)));
const shown = (v) => (Math.abs(v) >= 100 ? v.toFixed(0) : Number(v.toPrecision(3)).toString());

// a colour's reflectance is linear RGB; the picker speaks sRGB
const toLinear = (c) => (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);
const toSRGB = (c) => (c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055);
const numbers = (text) => String(text).split(/[\s,]+/).filter(Boolean).map(Number);
const hex = (rgb) => "#" + rgb.map((c) => Math.round(255 * toSRGB(Math.min(1, Math.max(0, c)))).toString(16).padStart(2, "0")).join("");
const fromHex = (h) => [1, 3, 5].map((i) => Number(toLinear(parseInt(h.slice(i, i + 2), 16) / 255).toFixed(4)));

/** The value a parameter has now: the page's choice, else the file's. */
function current(p) {
  const v = state.parameters[p.name];
  if (v !== undefined) return v;
  return p.kind === "number" ? Number(p.value) : p.kind === "colour" ? numbers(p.value) : p.value;
}

/** The rows of the Scene parameters section, afresh for the scene shown. */
export function buildParameters() {
  const params = sceneParameters();
  $("parameters-settings").hidden = params.length === 0;
  const rows = params.map((p) => {
    const row = document.createElement("div");
    row.className = "row parameter";
    const id = `param-${p.name}`;
    const label = Object.assign(document.createElement("label"), { htmlFor: id, textContent: p.label || p.name, title: `$${p.name}` });
    let input;
    if (p.kind === "number") {
      input = Object.assign(document.createElement("input"), { type: "range", id, min: 0, max: STEPS, step: 1 });
      input.value = toSlider(p, current(p));
      const out = Object.assign(document.createElement("output"), { htmlFor: id, textContent: shown(current(p)) });
      input.addEventListener("input", () => { const v = Number(toValue(p, Number(input.value)).toPrecision(4)); out.textContent = shown(v); changed(p, v, true); });
      input.addEventListener("change", () => changed(p, Number(toValue(p, Number(input.value)).toPrecision(4)), false));
      input.title = `${p.minimum} … ${p.maximum}${p.log ? " (logarithmic)" : ""}; the file's value ${p.value}`;
      row.append(label, input, out);
    } else if (p.kind === "colour") {
      input = Object.assign(document.createElement("input"), { type: "color", id, value: hex(current(p)) });
      input.addEventListener("input", () => changed(p, fromHex(input.value), true));
      input.addEventListener("change", () => changed(p, fromHex(input.value), false));
      input.title = `linear RGB; the file's value ${p.value}`;
      row.append(label, input);
    } else {
      input = Object.assign(document.createElement("input"), { type: "text", id, value: current(p), maxLength: 64, size: 10 });
      input.addEventListener("change", () => changed(p, input.value, false));
      input.title = `the file's value ${p.value}; the server checks what you type`;
      row.append(label, input);
    }
    return row;
  });
  $("parameters").replaceChildren(...rows);
}

/** One parameter changed: preview while it is dragged, render once it is let go. */
function changed(p, value, dragging) {
  state.parameters = { ...state.parameters, [p.name]: value };
  preview(dragging);
}

/** Render what changed (parameters or the camera): while it moves, every pane at a low
 * resolution and a few spp, no more often than the server's message rate allows; once it is
 * still, progressively at the page's own resolution. */
export function preview(moving) {
  clearTimeout(still);
  if (!moving) { state.moving = false; clearTimeout(pending); pending = null; sendAll(); return; }
  state.moving = true;
  const gap = Math.max(120, 70 * state.panes.length);      // 20 messages a second, the panes' share
  const wait = lastSent + gap - performance.now();
  if (wait <= 0) { lastSent = performance.now(); sendAll(); }
  else if (!pending) pending = setTimeout(() => { pending = null; lastSent = performance.now(); sendAll(); }, wait);
  still = setTimeout(() => preview(false), STILL_MS + gap);
}

/** Back to the file's values. */
function resetParameters() {
  state.parameters = {};
  buildParameters();
  sendAll();
}

export function wireParameters() {
  $("parameters-reset").addEventListener("click", resetParameters);
  window.pathlab.parameters = { list: sceneParameters, values: () => state.parameters };
}
