// The form: the scene, the comparison and the estimator settings of the selected pane. Every
// form control that says what is rendered is filled, read and wired here.

import { $, state, rt, query, selectedPane } from "./state.js";
import { sendAll, sendPane, sendSync } from "./connection.js";
import { updatePaneHead, setPaneCount } from "./panes.js";
import { PRESETS, applyPreset } from "./presets.js";
import { clearInspect } from "./pointer.js";
import { scheduleStats } from "./stats.js";

const SCENE_TITLES = { cbox: "Cornell box", veach_mis: "Veach MIS plates", many_lights: "Many lights",
  cbox_spheres: "Cornell box with spheres" };

// where a mistake means something (as renderer/settings.py refuses the rest)
const MISTAKE_NEEDS = { "double-count": (s) => s.estimator !== "bsdf", "no-selection-pdf": (s) => s.estimator !== "bsdf",
  "no-mis-weights": (s) => s.estimator === "mis", "wrong-pdf": (s) => s.hemisphere === "cosine",
  "rr-no-compensation": (s) => s.russian_roulette };
const mistakeAllowed = (bug, s) => !bug || !MISTAKE_NEEDS[bug] || MISTAKE_NEEDS[bug](s);

/** The choices the server offers (its welcome message): scenes, mistakes, presets, limits. */
export function fillForm(msg) {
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
}

/** Show the settings of a pane in the form. */
export function loadForm(pane) {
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

/** The scene's own max depth, once the server said it, as the depth field's placeholder. */
export function setDepthPlaceholder(depth) {
  $("max-depth").placeholder = `scene: ${depth}`;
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
  const pane = selectedPane();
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

/** Equal-time comparisons read best against render time. */
export function syncChanged() {
  $("time-row").hidden = state.sync !== "time";
  if (state.sync === "time") { state.plotX = "seconds"; $("plot-x").value = "seconds"; scheduleStats(); }
}

export function wireForm() {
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
  if (["2", "4"].includes(query.get("scale"))) { state.scale = Number(query.get("scale")); $("resolution").value = query.get("scale"); }
}
