// A scene of one's own: a scene file, or a zip of one with its meshes and textures, sent to
// the server (server/uploads.py), which loads it with the same limits as any scene and names
// it for this page alone; the page lists it beside the server's scenes, and a class that
// follows is told its name. The server says in its welcome whether this page may (can_open:
// by default only a page opened on the server's own machine).

import { $, state } from "./state.js";
import { sendAll } from "./connection.js";
import { buildParameters } from "./parameters.js";
import { clearInspect } from "./pointer.js";

const MIB = 2 ** 20;

/** Put a scene the server described in the Scene select (once). */
export function addScene(entry) {
  if (!state.opened.some((s) => s.name === entry.name)) state.opened.push(entry);
  const scenes = state.welcome.scenes;
  if (!scenes.some((s) => s.name === entry.name)) scenes.push(entry);
  const sel = $("scene");
  if (![...sel.options].some((o) => o.value === entry.name)) sel.append(new Option(`${entry.title} (opened)`, entry.name));
}

/** A scene opened on another page (the instructor's), by its name: asked of the server. */
export async function fetchOpened(name) {
  const res = await fetch(`/api/scenes/opened/${encodeURIComponent(name)}`);
  if (!res.ok) throw new Error((await res.json()).detail);
  addScene(await res.json());
}

function say(text, bad) {
  const hint = $("open-hint");
  hint.hidden = !text;
  hint.textContent = text;
  hint.classList.toggle("bad", Boolean(bad));
}

async function openFile(file) {
  const max = state.welcome.limits.max_upload_mib;
  if (file.size > max * MIB) { say(`${file.name} is ${(file.size / MIB).toFixed(1)} MiB; this server opens scenes of at most ${max} MiB`, true); return; }
  say(`opening ${file.name}…`);
  let res;
  try {
    res = await fetch(`/api/scenes/open?filename=${encodeURIComponent(file.name)}`, { method: "POST", body: file,
      headers: { "Content-Type": "application/octet-stream" } });
  } catch (e) { say(`could not send ${file.name}: ${e.message || e}`, true); return; }
  const body = await res.json().catch(() => ({ detail: `the server answered ${res.status}` }));
  if (!res.ok) { say(body.detail.startsWith(file.name) ? body.detail : `${file.name}: ${body.detail}`, true); return; }
  addScene(body);
  say(`${file.name}: opened (only this page and its class see it)`);
  state.scene = body.name;
  $("scene").value = body.name;
  state.parameters = {};
  state.lookAt = null;
  state.paused = false;
  state.view.fitted = true;
  clearInspect();
  buildParameters();
  sendAll();
}

/** The Open button shows where the server lets this page open scenes. */
export function showOpen(welcome) {
  $("open-row").hidden = !welcome.can_open;
  $("open-file").accept = ".xml,.zip";
}

export function wireOpen() {
  $("open-scene").addEventListener("click", () => $("open-file").click());
  $("open-file").addEventListener("change", () => {
    const file = $("open-file").files[0];
    if (file) openFile(file);
    $("open-file").value = "";
  });
}
