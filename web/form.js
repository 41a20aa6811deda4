// The form: the scene, the comparison and the estimator settings of the selected pane. Every
// form control that says what is rendered is filled, read and wired here. The settings' choices,
// ranges, defaults and help, and what each mistake needs, come from the server's welcome
// message (its `settings`: server/protocol.py's settings_schema, made from renderer.Settings).

import { $, state, rt, query, selectedPane, defaults } from "./state.js";
import { sendAll, sendPane, sendSync } from "./connection.js";
import { setBounceBuffers } from "./frames.js";
import { updateHeads, setPaneCount } from "./panes.js";
import { PRESETS, applyPreset } from "./presets.js";
import { clearInspect } from "./pointer.js";
import { scheduleStats } from "./stats.js";
import { buildParameters } from "./parameters.js";
import { showOpen } from "./opened.js";

// the words the form shows for some choices (any other choice shows as its name)
const CHOICE_LABELS = { light_selection: { power: "by power", uniform: "uniform", tree: "light tree" },
  hemisphere: { cosine: "cosine-weighted", uniform: "uniform" },
  sampler: { independent: "independent", stratified: "stratified", sobol: "Sobol", null: "the scene's" } };
// the settings shown as a select of their choices, and the select
// (a setting that may be None gets a first choice "" for it)
const SELECTS = { heuristic: "heuristic", light_selection: "light-selection", hemisphere: "hemisphere", sampler: "sampler" };
// what each sampler (renderer/samplers) does with a pixel's passes
const SAMPLER_HINTS = { independent: "every number its own: relMSE ∝ 1/N",
  stratified: "jittered strata per pixel that refine as the passes come",
  sobol: "Owen-scrambled Sobol points per pixel: low discrepancy" };
// set by other controls than the settings form (the resolution select)
const NOT_IN_FORM = new Set(["width", "height"]);
// the splits of MIS's samples the select offers, n_l : n_b (light_samples, bsdf_samples)
const SPLITS = ["1:0", "0:1", "1:1", "1:3", "3:1", "4:4"];
const splitOf = (s) => (s.light_samples == null && s.bsdf_samples == null ? ""
  : `${s.light_samples ?? 1}:${s.bsdf_samples ?? 1}`);

/** What a split does: c_i = n_i / Σ n_j, and what a 0 turns off. */
function splitHint(s) {
  if (s.estimator !== "mis") return "needs MIS: a split of the samples between light and BSDF sampling";
  const v = splitOf(s);
  if (!v) return option("light_samples").none.replace("the scene's: ", "the scene's counts: ");
  const [nl, nb] = v.split(":").map(Number);
  if (nl === 0) return "light sampling off: direct light from BSDF samples alone (plain path tracing)";
  if (nb === 0) return "BSDF sampling of direct light off: light samples alone (next-event estimation)";
  return `${nl} light sample${nl > 1 ? "s" : ""} a vertex, ${nb} BSDF sample${nb > 1 ? "s" : ""} at the first: `
    + `c_light = ${nl}/${nl + nb}, w_i = c_i p_i / Σ c_j p_j`;
}

const schema = () => state.welcome?.settings;
const option = (name) => schema()?.options[name];

/** A mistake means something for the settings s where what it needs holds (as renderer.Settings refuses the rest). */
const mistakeAllowed = (name, s) => !name
  || Object.entries(schema()?.mistakes[name]?.needs ?? {}).every(([k, values]) => values.includes(s[k]));

/** The lowest value an integer setting takes: its minimum, or a special value below it (-1: unlimited). */
const lowest = (o) => Math.min(o.minimum, ...Object.keys(o.special).map(Number));

/** An integer setting from the text of its field, within the setting's range (fallback if no number). */
function readInt(text, o, fallback) {
  const v = Number.parseInt(text, 10);
  if (!Number.isFinite(v)) return fallback;
  const c = Math.max(lowest(o), o.maximum === null ? v : Math.min(o.maximum, v));
  return String(c) in o.special || c >= o.minimum ? c : o.minimum;
}

function numberField(id, o) {
  const el = $(id);
  el.min = lowest(o);
  if (o.maximum !== null) el.max = o.maximum;
  const special = Object.entries(o.special).map(([v, meaning]) => `${v}: ${meaning}`);
  el.title = o.help + (special.length ? ` (${special.join("; ")})` : "");
}

/** The settings' controls from the server's schema: choices, ranges, help, the mistakes. */
function fillSettings(sc) {
  for (const [name, o] of Object.entries(sc.options)) if (!NOT_IN_FORM.has(name)) defaults[name] = o.default;
  for (const p of state.panes) p.settings = { ...defaults, ...p.settings };
  for (const [name, id] of Object.entries(SELECTS)) {
    const o = sc.options[name];
    const choices = o.choices.map((c) => new Option(CHOICE_LABELS[name]?.[c] ?? c, c));
    if (o.none !== null) {
      const none = new Option(CHOICE_LABELS[name]?.null ?? o.none, "");
      none.title = o.none;
      choices.unshift(none);
    }
    $(id).replaceChildren(...choices);
    $(id).title = o.help;
  }
  const split = [new Option("the scene's", ""), ...SPLITS.map((v) => new Option(v, v))];
  split[0].title = sc.options.light_samples.none;
  $("split").replaceChildren(...split);
  $("split").title = `${sc.options.light_samples.help}; ${sc.options.bsdf_samples.help}`;
  numberField("max-depth", sc.options.max_depth);
  numberField("seed", sc.options.seed);
  $("rr").title = sc.options.russian_roulette.help;
  const none = sc.options.mistake.none;
  $("mistake").replaceChildren(new Option(`none: ${none}`, ""), ...Object.entries(sc.mistakes).map(([m, { rule }]) => {
    const opt = new Option(m, m);
    opt.title = rule;           // the rule it breaks and what to look for
    return opt;
  }));
  $("mistake").title = sc.options.mistake.help;
  $("bounce").max = sc.max_bounces - 1;
  setBounceBuffers(sc.max_bounces);
}

/** The choices the server offers (its welcome message): scenes, settings, mistakes, presets, limits. */
export function fillForm(msg) {
  for (const s of state.opened) if (!msg.scenes.some((t) => t.name === s.name)) msg.scenes.push(s);
  showOpen(msg);
  const names = msg.scenes.map((s) => s.name);
  if (!names.includes(state.scene)) state.scene = query.get("scene") && names.includes(query.get("scene")) ? query.get("scene") : msg.default_scene;
  const sel = $("scene");
  sel.replaceChildren(...msg.scenes.map((s) => new Option(`${s.title || s.name}${s.has_reference ? "  ◆" : ""}${state.opened.includes(s) ? " (opened)" : ""}`, s.name)));
  sel.value = state.scene;
  sel.title = "◆ = a converged reference image exists";
  $("target-spp").max = msg.limits.max_spp;
  fillSettings(msg.settings);
  const presetSel = $("preset");
  presetSel.replaceChildren(new Option("— choose a comparison —", ""),
    ...PRESETS.filter((p) => names.includes(p.scene)).map((p) => new Option(p.label, p.id)));
  loadForm(selectedPane());
  buildParameters();
}

/** Show the settings of a pane in the form (once the server said what they may be). */
export function loadForm(pane) {
  if (!schema()) return;
  const s = pane.settings;
  $("direct").checked = s.estimator !== "bsdf";
  $("mis").checked = s.estimator === "mis" || (s.estimator === "bsdf" && pane.misWanted !== false);
  $("mis").disabled = s.estimator === "bsdf";
  $("heuristic").value = s.heuristic;
  $("heuristic").disabled = s.estimator !== "mis";
  $("light-selection").value = s.light_selection;
  $("light-selection").disabled = s.estimator === "bsdf";
  const split = splitOf(s);
  if (split && ![...$("split").options].some((o) => o.value === split)) $("split").append(new Option(split, split));
  $("split").value = split;
  $("split").disabled = s.estimator !== "mis";
  $("split-hint").textContent = splitHint(s);
  $("hemisphere").value = s.hemisphere;
  $("sampler").value = s.sampler ?? "";
  $("sampler-hint").textContent = s.sampler ? SAMPLER_HINTS[s.sampler] ?? "" : option("sampler").none;
  $("max-depth").value = s.max_depth ?? "";
  $("rr").checked = s.russian_roulette;
  $("target-spp").value = pane.target_spp;
  $("seed").value = s.seed;
  loadMistake(s);
  const info = rt.get(pane.id)?.info;
  $("max-depth").placeholder = info ? `scene: ${info.scene_max_depth}` : "scene";
  $("direct-hint").textContent = s.estimator === "bsdf" ? "off: plain path tracing, light found only by BSDF-sampled rays that hit it"
    : "on: a light sample at every vertex (next-event estimation)";
  $("mis-hint").textContent = s.estimator === "mis" ? "light and BSDF samples, weighted by the heuristic"
    : s.estimator === "nee" ? "off: direct light from light samples only" : "needs direct illumination";
}

// "spot the mistake": while it is hidden, every pane's select says so (the correct panes' too)
const HIDDEN = "?";

function loadMistake(s) {
  const select = $("mistake");
  const hidden = [...select.options].find((o) => o.value === HIDDEN);
  if (state.mistakeHidden && !hidden) select.append(new Option("hidden: which pane is wrong?", HIDDEN));
  if (!state.mistakeHidden && hidden) hidden.remove();
  select.disabled = state.mistakeHidden;
  select.value = state.mistakeHidden ? HIDDEN : s.mistake ?? "";
  for (const opt of select.options) opt.disabled = opt.value !== HIDDEN && !mistakeAllowed(opt.value, s);
  $("mistake-hint").textContent = state.mistakeHidden
    ? "One pane has a mistake: which one, and which rule does it break? Compare with the reference (Shift) and watch the error plot."
    : s.mistake ? schema().mistakes[s.mistake]?.rule ?? "" : option("mistake").none;
  $("reveal").hidden = !state.mistakeHidden;
}

/** The mistake chosen in the form for a comparison (the one hidden now if it is hidden). */
export function chosenMistake() {
  const v = $("mistake").value;
  if (v && v !== HIDDEN) return v;
  return state.mistakeHidden ? state.panes.find((p) => p.settings.mistake)?.settings.mistake ?? null : null;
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
  if (!schema()) return;
  const pane = selectedPane();
  const s = pane.settings;
  pane.misWanted = $("mis").checked;
  s.estimator = readEstimator();
  s.heuristic = $("heuristic").value;
  s.light_selection = $("light-selection").value;
  // the split is MIS's: without MIS the estimator takes one strategy, at the scene's counts
  const split = s.estimator === "mis" ? $("split").value : "";
  [s.light_samples, s.bsdf_samples] = split ? split.split(":").map(Number) : [null, null];
  s.hemisphere = $("hemisphere").value;
  s.sampler = $("sampler").value || null;
  const md = $("max-depth").value.trim();
  s.max_depth = md === "" ? null : readInt(md, option("max_depth"), null);
  s.russian_roulette = $("rr").checked;
  s.seed = readInt($("seed").value, option("seed"), option("seed").default);
  if (!state.mistakeHidden) s.mistake = $("mistake").value || null;    // a hidden mistake stays
  if (!mistakeAllowed(s.mistake, s)) s.mistake = null;   // e.g. no-mis-weights once MIS is off
  if (!state.panes.some((p) => p.settings.mistake)) state.mistakeHidden = false;
  pane.target_spp = intOr($("target-spp").value, 64, 1, state.welcome?.limits.max_spp ?? 65536);
  state.paused = false;
  loadForm(pane);
  updateHeads();          // a title names the settings in which the panes differ
  sendPane(pane);
}

/** Equal-time comparisons read best against render time. */
export function syncChanged() {
  $("time-row").hidden = state.sync !== "time";
  if (state.sync === "time") { state.plotX = "seconds"; $("plot-x").value = "seconds"; scheduleStats(); }
}

export function wireForm() {
  for (const id of ["direct", "mis", "heuristic", "light-selection", "split", "hemisphere", "sampler", "max-depth", "rr", "target-spp", "seed", "mistake"])
    $(id).addEventListener("change", formChanged);
  $("scene").addEventListener("change", () => {
    state.scene = $("scene").value;
    state.paused = false;
    state.parameters = {};       // another scene: its own parameters and camera
    state.lookAt = null;
    buildParameters();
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
