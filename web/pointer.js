// The pointer over a pane: drag to pan, wheel or pinch to zoom, hover for the pixel's values,
// click (or tap) to inspect the pixel's sample paths, which the inspector lists.

import { $, state, rt, PANE_NAMES } from "./state.js";
import { renderInspector } from "./inspector.js";
import { send } from "./connection.js";
import { selectPane } from "./panes.js";
import { drawOverlays, panTo, readout, toImage, zoomBy } from "./view.js";

export function attachPointer(wrap, pane) {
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
    if (drag.moved) panTo(drag.cx - dx / state.view.zoom, drag.cy - dy / state.view.zoom);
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
