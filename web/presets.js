// The comparisons of the Preset menu: a scene and the panes' settings, set up in one choice.

import { $, state, newPane } from "./state.js";
import { send, sendAll, sendSync } from "./connection.js";
import { buildPanes } from "./panes.js";
import { chosenMistake, syncChanged } from "./form.js";
import { clearInspect } from "./pointer.js";

export const PRESETS = [
  { id: "fig16.1", label: "Direct illumination at 1 / 4 / 16 spp (fig. 16.1)", scene: "cbox", sync: "none",
    panes: [["bsdf", 1], ["bsdf", 4], ["bsdf", 16], ["nee", 1], ["nee", 4], ["nee", 16]]
      .map(([estimator, spp]) => ({ settings: { estimator }, target_spp: spp })) },
  { id: "fig16.3", label: "Light / BSDF / MIS on the Veach plates (fig. 16.3)", scene: "veach_mis", sync: "spp",
    panes: ["nee", "bsdf", "mis"].map((estimator) => ({ settings: { estimator }, target_spp: 64 })) },
  // the chapter's n_i = c_i·N: more light samples or more BSDF samples, each plate its own answer
  { id: "split", label: "MIS split 1:3 / 1:1 / 3:1 light : BSDF samples (Veach plates)", scene: "veach_mis", sync: "spp",
    panes: [[1, 3], [1, 1], [3, 1]].map(([light_samples, bsdf_samples]) => ({
      settings: { estimator: "mis", light_samples, bsdf_samples }, target_spp: 256 })) },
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
  // quasi-Monte Carlo beside Monte Carlo: one column per sampler, DI off (top) and on (below)
  ...[["cbox", "Cornell box"], ["veach_mis", "Veach plates"]].map(([scene, title]) => ({
    id: `samplers-${scene}`, label: `Independent / stratified / Sobol, DI off and on (${title})`, scene, sync: "spp",
    panes: ["bsdf", "nee"].flatMap((estimator) => ["independent", "stratified", "sobol"]
      .map((sampler) => ({ settings: { estimator, sampler }, target_spp: 256 }))) })),
  // one pane, A or B at random, takes the mistake chosen in the page ("Introduce a mistake"),
  // no-cosine if none is; which one, and the mistake, stay hidden until revealed
  { id: "mistake", label: "Spot the mistake: the correct estimator beside the mistake chosen", scene: "cbox", sync: "spp",
    mistakeFromPage: true,
    panes: [{ settings: { estimator: "mis" }, target_spp: 256 }, { settings: { estimator: "mis" }, target_spp: 256 }] },
];

export function applyPreset(id) {
  const preset = PRESETS.find((p) => p.id === id);
  if (!preset) return;
  for (const p of state.panes.slice(preset.panes.length)) send({ type: "remove_pane", pane: p.id });
  state.scene = preset.scene;
  $("scene").value = preset.scene;
  state.sync = preset.sync;
  $("sync").value = preset.sync;
  syncChanged();
  state.paused = false;
  const mistake = preset.mistakeFromPage ? chosenMistake() ?? "no-cosine" : null;
  state.panes = preset.panes.map((p, i) => newPane(i, p));
  state.selected = 0;
  if (mistake) {
    // double counting is NEE's rule: both panes light-sample, so their titles tell nothing
    if (mistake === "double-count") state.panes.forEach((p) => { p.settings.estimator = "nee"; });
    state.panes[Math.random() < 0.5 ? 0 : 1].settings.mistake = mistake;
  }
  state.mistakeHidden = Boolean(mistake);
  clearInspect();
  $("pane-count").value = String(state.panes.length);
  buildPanes();
  sendSync();
  sendAll();
}
