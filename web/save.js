// Save the selected pane: its image as shown (PNG, with the exposure, at the image's own
// resolution), its linear image and standard error (OpenEXR, made by the server from the
// render itself, float32), and its error curve (CSV).

import { $, state, rt, selectedPane, PANE_NAMES } from "./state.js";
import { imageCanvas } from "./display.js";
import { send, notice } from "./connection.js";
import { drawParams } from "./view.js";
import { compareParams } from "./compare.js";

const HISTORY_COLUMNS = ["spp", "seconds", "rel_stderr", "relmse_estimate", "relmse_vs_reference"];

function fileBase(pane) {
  const s = pane.settings, r = rt.get(pane.id);
  const spp = r?.stats?.spp ?? r?.spp ?? 0;
  return `${state.scene}-${PANE_NAMES[state.panes.indexOf(pane)]}-${s.estimator}${s.mistake ? `-${s.mistake}` : ""}-${spp}spp`;
}

function download(href, filename) {
  const a = Object.assign(document.createElement("a"), { href, download: filename });
  document.body.append(a);
  a.click();
  a.remove();
}

function savePng() {
  const pane = selectedPane(), r = rt.get(pane.id);
  const p = drawParams();
  const compare = compareParams(pane, p.component === "total" ? "mean" : p.component);
  const canvas = r?.display && !r.info?.note && imageCanvas(r.display.layers, { ...p, compare });
  if (!canvas) { notice("nothing to save yet: the pane has no image"); return; }
  canvas.toBlob((blob) => {
    const url = URL.createObjectURL(blob);
    download(url, `${fileBase(pane)}.png`);
    setTimeout(() => URL.revokeObjectURL(url), 10_000);
  }, "image/png");
}

function saveCsv() {
  const pane = selectedPane(), r = rt.get(pane.id);
  if (!r?.history.length) { notice("nothing to save yet: the error curve has no point"); return; }
  const rows = r.history.map((h) => h.map((v) => (v === null || v === undefined ? "" : String(v))).join(","));
  const blob = new Blob([[HISTORY_COLUMNS.join(","), ...rows].join("\n") + "\n"], { type: "text/csv" });
  const url = URL.createObjectURL(blob);
  download(url, `${fileBase(pane)}-error.csv`);
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** The server's answer to a save: the EXR file to fetch. */
export function onDownload(msg) {
  download(msg.url, msg.filename);
}

export function wireSave() {
  $("save-png").addEventListener("click", savePng);
  $("save-csv").addEventListener("click", saveCsv);
  $("save-exr").addEventListener("click", () => send({ type: "save", pane: selectedPane().id }));
}
