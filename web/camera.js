// Moving the camera in the image: in camera mode (C, or the Camera button), or with Alt held,
// drag to orbit around the point looked at, Ctrl-drag (or the right button) to pan, the wheel
// or a pinch to dolly; every pane moves together. While it moves the panes render a
// low-resolution preview, and progressively again once it is still (parameters.js). The
// view is a Mitsuba <lookat> (origin, target, up), which the server renders (look_at) and a
// class follows; Reset puts the scene's own camera back.

import { $, state, rt } from "./state.js";
import { sendAll } from "./connection.js";
import { preview } from "./parameters.js";

const ORBIT = 0.005;             // radians a pixel of drag turns
const PAN = 0.0015;              // of the distance to the target, a pixel
const MIN_PITCH = 0.03;          // radians kept from straight up or down

const sub = (a, b) => a.map((x, i) => x - b[i]);
const add = (a, b) => a.map((x, i) => x + b[i]);
const mul = (a, s) => a.map((x) => x * s);
const dot = (a, b) => a.reduce((s, x, i) => s + x * b[i], 0);
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => Math.hypot(...a);
const unit = (a) => mul(a, 1 / (norm(a) || 1));
/** v turned by angle a about the unit axis k (Rodrigues' formula). */
const rotate = (v, k, a) => add(add(mul(v, Math.cos(a)), mul(cross(k, v), Math.sin(a))), mul(k, dot(k, v) * (1 - Math.cos(a))));

/** The scene's own camera, as the server describes it (the first pane's). */
const sceneCamera = () => [...rt.values()].find((r) => r.info?.camera)?.info.camera ?? null;

/** The camera now: { origin, target, up } of the page's look_at, else the scene's. */
export function cameraNow() {
  if (state.lookAt) { const l = state.lookAt; return { origin: l.slice(0, 3), target: l.slice(3, 6), up: l.slice(6, 9) }; }
  const c = sceneCamera();
  return c && { origin: c.origin, target: c.target, up: c.up };
}

function setCamera(c, moving) {
  state.lookAt = [...c.origin, ...c.target, ...c.up].map((x) => Number(x.toPrecision(7)));
  updateCameraBar();
  preview(moving);
}

/** Turn the camera about its target: dx about the scene's up, dy over the top. */
export function orbit(dx, dy, moving = true) {
  const c = cameraNow();
  if (!c) return;
  const up = unit(sceneCamera()?.up ?? c.up);
  let v = sub(c.origin, c.target);
  v = rotate(v, up, -dx * ORBIT);
  const right = unit(cross(up, v));
  const pitch = Math.acos(Math.max(-1, Math.min(1, dot(unit(v), up))));
  const turn = Math.max(MIN_PITCH - pitch, Math.min(Math.PI - MIN_PITCH - pitch, -dy * ORBIT));
  v = rotate(v, right, -turn);
  setCamera({ origin: add(c.target, v), target: c.target, up }, moving);
}

/** Slide the camera and its target across the view. */
export function pan(dx, dy, moving = true) {
  const c = cameraNow();
  if (!c) return;
  const v = sub(c.origin, c.target), d = norm(v);
  const right = unit(cross(c.up, v)), up = unit(cross(v, right));
  const step = add(mul(right, -dx * PAN * d), mul(up, dy * PAN * d));
  setCamera({ origin: add(c.origin, step), target: add(c.target, step), up: c.up }, moving);
}

/** Move towards the target (f < 1) or away from it (f > 1). */
export function dolly(f, moving = true) {
  const c = cameraNow();
  if (!c) return;
  const size = sceneCamera()?.size ?? 1;
  const v = sub(c.origin, c.target);
  const d = Math.max(1e-3 * size, Math.min(100 * size, norm(v) * f));
  setCamera({ origin: add(c.target, mul(unit(v), d)), target: c.target, up: c.up }, moving);
}

export function resetCamera() {
  state.lookAt = null;
  updateCameraBar();
  sendAll();
}

export const cameraMode = () => state.cameraMode;

export function setCameraMode(on) {
  state.cameraMode = on;
  updateCameraBar();
}

function updateCameraBar() {
  $("camera-mode").setAttribute("aria-pressed", String(state.cameraMode));
  $("camera-mode").textContent = state.cameraMode ? "Moving the camera" : "Move the camera";
  document.body.classList.toggle("camera-mode", state.cameraMode);
  $("camera-reset").disabled = !state.lookAt;
  $("camera-hint").textContent = state.cameraMode
    ? "drag: orbit · Ctrl-drag or right button: pan · wheel or pinch: dolly"
    : "or hold Alt and drag in the image";
}

/** The pointer's part when it moves the camera: true if this press is the camera's. */
export function cameraDown(ev) {
  return state.cameraMode || ev.altKey;
}

/** A drag of (dx, dy) pixels since the last move; pan with Ctrl or the right button. */
export function cameraDrag(ev, dx, dy, panning) {
  if (panning || ev.ctrlKey || ev.metaKey) pan(dx, dy);
  else orbit(dx, dy);
}

export function wireCamera() {
  $("camera-mode").addEventListener("click", () => setCameraMode(!state.cameraMode));
  $("camera-reset").addEventListener("click", resetCamera);
  updateCameraBar();
  window.pathlab.camera = { now: cameraNow, orbit, pan, dolly, reset: resetCamera, mode: setCameraMode };
}
