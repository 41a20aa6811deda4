// The pointer over a pane: drag to pan, wheel or pinch to zoom, hover for the pixel's values,
// click (or tap) to inspect the pixel's sample paths, which the inspector lists.

import { $, state, rt, PANE_NAMES } from "./state.js";
import { renderInspector } from "./inspector.js";
import { send } from "./connection.js";
import { selectPane } from "./panes.js";
import { drawOverlays, panTo, readout, toImage, zoomBy } from "./view.js";
import { cameraDown, cameraDrag, cameraMode, dolly } from "./camera.js";
import { preview } from "./parameters.js";

export function attachPointer(wrap, pane) {
  let drag = null;
  const touches = new Map();         // pointer id -> [x, y] of the fingers down
  let pinch = null;                  // two fingers: { d: their distance at the start, zoom }
  const spread = () => { const [a, b] = [...touches.values()]; return Math.hypot(a[0] - b[0], a[1] - b[1]) || 1; };
  const middle = () => { const [a, b] = [...touches.values()]; return { clientX: (a[0] + b[0]) / 2, clientY: (a[1] + b[1]) / 2 }; };
  wrap.addEventListener("contextmenu", (ev) => { if (cameraMode()) ev.preventDefault(); });
  wrap.addEventListener("pointerdown", (ev) => {
    const camera = cameraDown(ev);
    if (ev.button !== 0 && !(camera && ev.button === 2)) return;
    try { wrap.setPointerCapture(ev.pointerId); } catch (e) { /* a pointer already gone */ }
    if (ev.pointerType === "touch") touches.set(ev.pointerId, [ev.clientX, ev.clientY]);
    if (touches.size === 2) { drag = null; pinch = { d: spread(), zoom: state.view.zoom, camera: cameraMode() }; return; }
    drag = { id: ev.pointerId, x: ev.clientX, y: ev.clientY, cx: state.view.cx, cy: state.view.cy, moved: false,
      camera, panning: ev.button === 2, lx: ev.clientX, ly: ev.clientY };
  });
  wrap.addEventListener("pointermove", (ev) => {
    if (touches.has(ev.pointerId)) touches.set(ev.pointerId, [ev.clientX, ev.clientY]);
    if (pinch && touches.size === 2) {
      if (pinch.camera) { const d = spread(); dolly(pinch.d / d); pinch.d = d; return; }   // fingers apart: closer
      zoomBy(pinch.zoom * spread() / pinch.d / state.view.zoom, toImage(wrap, middle()));
      return;
    }
    hover(wrap, pane, ev);
    if (!drag || drag.id !== ev.pointerId) return;
    const dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
    if (Math.abs(dx) + Math.abs(dy) > 3) { drag.moved = true; wrap.classList.add("dragging"); }
    if (drag.moved && drag.camera) { cameraDrag(ev, ev.clientX - drag.lx, ev.clientY - drag.ly, drag.panning); drag.lx = ev.clientX; drag.ly = ev.clientY; }
    else if (drag.moved) panTo(drag.cx - dx / state.view.zoom, drag.cy - dy / state.view.zoom);
  });
  const end = (ev) => {
    touches.delete(ev.pointerId);
    if (touches.size < 2 && pinch) { if (pinch.camera) preview(false); pinch = null; }
    if (!drag || drag.id !== ev.pointerId) return;
    wrap.classList.remove("dragging");
    const clicked = !drag.moved;
    if (drag.camera && drag.moved) preview(false);       // still again: render progressively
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
    if (cameraMode() || ev.altKey) { dolly(ev.deltaY < 0 ? 1 / 1.1 : 1.1); return; }
    zoomBy(ev.deltaY < 0 ? 1.15 : 1 / 1.15, toImage(wrap, ev));
  }, { passive: false });
}

function hover(wrap, pane, ev) {
  const [ix, iy] = toImage(wrap, ev);
  $("hover-info").textContent = readout(pane, Math.floor(ix), Math.floor(iy));
}

// -- the path inspector ---------------------------------------------------------------------
function inspectAt(wrap, pane, ev) {
  const r = rt.get(pane.id);
  if (!r?.info) return;
  const [ix, iy] = toImage(wrap, ev);
  const x = Math.floor(ix), y = Math.floor(iy);
  if (x < 0 || y < 0 || x >= r.info.width || y >= r.info.height) return;
  $("inspector-body").replaceChildren(Object.assign(document.createElement("p"), { className: "hint", textContent: `tracing pixel (${x}, ${y})…` }));
  send({ type: "inspect", pane: pane.id, x, y, n_paths: 4 });
}

export function onInspect(msg) {
  const r = rt.get(msg.pane);
  if (!r || msg.gen !== r.gen) return;
  state.inspect = { pane: msg.pane, result: msg };
  const idx = state.panes.findIndex((p) => p.id === msg.pane);
  renderInspector($("inspector-body"), msg, PANE_NAMES[idx] ?? "?");
  drawOverlays();
}

export function showInspectError(msg) {
  state.inspect = { pane: msg.pane, result: { error: msg.message } };
  renderInspector($("inspector-body"), state.inspect.result, "");
}

export function clearInspect() {
  state.inspect = null;
  $("inspector-body").replaceChildren();
  drawOverlays();
}
