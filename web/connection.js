// The connection to the server: one WebSocket (server/protocol.py), reconnected when it drops;
// the messages the page sends for its panes, and what it does with those it receives.

import { parseFrame } from "./frames.js";
import { $, state, rt, runtime, paneById, selectedPane, classroom } from "./state.js";
import { fillForm, setDepthPlaceholder } from "./form.js";
import { updateHeads, updatePaneHead } from "./panes.js";
import { layoutPanes } from "./layout.js";
import { fit, scheduleDraw } from "./view.js";
import { clearInspect, onInspect, showInspectError } from "./pointer.js";
import { scheduleStats } from "./stats.js";
import { applyClassState, publishClass } from "./lecture.js";
import { onDownload } from "./save.js";

const REFUSED_RETRY_MS = 10000;
const PREVIEW_SPP = 4;       // what a pane renders while the camera or a parameter moves
let ws = null;
let reconnectDelay = 500;
let refusal = null;        // the server's connection_limit message, shown until a connection is let in

export function connect() {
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

export function send(msg) {
  if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(msg));
  // a page that leads a class tells it of every change of its renders
  if (classroom.lead && ["set_pane", "remove_pane", "sync", "control"].includes(msg.type)) publishClass();
}

function setConnection(text, cls) {
  const c = $("connection");
  c.textContent = text;
  c.className = `connection ${cls}`;
}

let noticeTimer = null;
export function notice(text) {
  setConnection(text, "bad");
  clearTimeout(noticeTimer);
  noticeTimer = setTimeout(() => setConnection(ws && ws.readyState === WebSocket.OPEN ? "connected" : "disconnected", ws && ws.readyState === WebSocket.OPEN ? "ok" : "bad"), 6000);
}

// -- what the page sends --------------------------------------------------------------------
function paneMessage(p) {
  const d = state.display;
  const component = d.component === "bounce" ? `bounce${d.bounce}` : d.component;
  // a setting left at null takes the server's default (the scene's depth, the correct estimator);
  // one whose default is not null (the sampler: null is the scene's) sends its null
  const options = state.welcome?.settings?.options ?? {};
  const settings = Object.fromEntries(Object.entries(p.settings)
    .filter(([k, v]) => v !== null || (options[k] && options[k].default !== null)));
  // a reduced resolution: the server divides the scene's size (the page need not know it);
  // while the camera or a parameter moves, a preview: a quarter of that and a few samples
  const scale = state.moving ? Math.min(8, Math.max(4, 4 * state.scale)) : state.scale;
  const msg = { type: "set_pane", pane: p.id, scene: state.scene, settings, target_spp: state.moving ? Math.min(p.target_spp, PREVIEW_SPP) : p.target_spp,
    view: { component, heatmap: d.heatmap }, paused: state.paused && !state.moving, scale };
  if (Object.keys(state.parameters).length) msg.parameters = state.parameters;
  if (state.lookAt) msg.look_at = state.lookAt;
  return msg;
}

export const sendPane = (p) => state.scene && send(paneMessage(p));
export const sendAll = () => state.panes.forEach(sendPane);
export const sendSync = () => send({ type: "sync", mode: state.sync, target_seconds: state.sync === "time" ? state.timeBudget : null });

export function control(action) {
  if (action === "pause" || action === "step") state.paused = true;
  if (action === "resume") state.paused = false;
  send({ type: "control", action, pane: null });
}

// -- what the server sends ------------------------------------------------------------------
function onJSON(msg) {
  switch (msg.type) {
    case "welcome": return onWelcome(msg);
    case "pane": return onPaneAck(msg);
    case "stats": return onStats(msg);
    case "inspect": return onInspect(msg);
    case "error": return onError(msg);
    case "queue": return onQueue(msg);
    case "download": return onDownload(msg);
    default: return undefined;
  }
}

function onWelcome(msg) {
  state.welcome = msg;
  refusal = null;
  fillForm(msg);
  sendSync();
  sendAll();
  if (classroom.pending) applyClassState(classroom.pending);
}

function onPaneAck(msg) {
  const pane = paneById(msg.pane);
  if (!pane) return;
  const r = runtime(msg.pane);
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
  if (newSize) { layoutPanes(); if (state.view.fitted) requestAnimationFrame(fit); }
  if (pane.id === selectedPane()?.id) setDepthPlaceholder(msg.scene_max_depth);
  updateHeads();          // the scene's depth may name a pane's

  scheduleDraw(pane.id);
  scheduleStats();
}

function onStats(msg) {
  const r = rt.get(msg.pane);
  if (!r || msg.gen !== r.gen) return;
  if (msg.history_reset) r.history = [];
  r.history.push(...msg.history);
  r.stats = msg;
  const pane = paneById(msg.pane);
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
    if (r.ahead !== null) { r.ahead = null; const pane = paneById(f.pane); if (pane) updatePaneHead(pane); }
  }
  scheduleDraw(f.pane);
}

/** Before its first frame a render waits for a worker: the server says how many go first. */
function onQueue(msg) {
  const r = rt.get(msg.pane);
  if (!r || msg.gen !== r.gen || r.spp) return;      // past the queue once this render shows a frame
  r.ahead = msg.ahead;
  r.room = Boolean(msg.room);
  const pane = paneById(msg.pane);
  if (pane) updatePaneHead(pane);
  scheduleStats();
}

// a refusal or a freed render shows on its pane; other refusals on the connection line
function onError(msg) {
  if (msg.code === "connection_limit") { refusal = msg.message; setConnection(`refused: ${msg.message}`, "bad"); return; }
  if (msg.pane !== undefined && (msg.code === "render_failed" || msg.code === "render_freed"
      || msg.request === "set_pane" || msg.request === "control")) {
    const r = runtime(msg.pane);
    r.error = msg.message;
    const pane = paneById(msg.pane);
    if (pane) updatePaneHead(pane);
  } else if (msg.request === "inspect" || msg.code?.startsWith("inspect")) {
    showInspectError(msg);
  } else {
    notice(`server: ${msg.message}`);
  }
  console.warn("server error", msg);
}
