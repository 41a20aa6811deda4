// The lecture and the class: presentation mode (P) and the lecture's steps (← →), a class link
// that makes other pages follow this one, and the following page's side (server/follow.py).

import { $, state, query, newPane, classroom, PANE_NAMES } from "./state.js";
import { openClass, classLink, publisher, follow, hasKeptClass } from "./follow.js";
import { notice, send, sendAll, sendSync } from "./connection.js";
import { syncChanged } from "./form.js";
import { buildPanes, selectPane, updateHeads } from "./panes.js";
import { setupFolding } from "./layout.js";
import { clearInspect } from "./pointer.js";
import { scheduleStats } from "./stats.js";
import { buildParameters } from "./parameters.js";
import { fetchOpened } from "./opened.js";

// what a follower keeps its own: how it looks at the instructor's renders
const OWN_CONTROLS = new Set(["exposure", "component", "bounce", "heatmap", "heat-max", "colormap", "inspect-on-click"]);

export const presenting = () => document.body.classList.contains("presenting");

export function setPresenting(on) {
  if (on === presenting()) return;
  document.body.classList.toggle("presenting", on);
  $("present").setAttribute("aria-pressed", String(on));
  updateLectureBar();
  scheduleStats();         // the plot's type grows or shrinks with it
}

/** A comparison set up whole: a lecture step, or the state of the class followed. Panes of the
 * same count keep their canvases; a new scene or resolution is fitted afresh. */
function showSetup(setup) {
  const names = state.welcome?.scenes.map((s) => s.name) || [];
  if (!names.includes(setup.scene) && setup.scene.startsWith("upload-") && classroom.following) {
    // a scene the instructor opened from a file: its name is the class's to ask for
    fetchOpened(setup.scene).then(() => showSetup(setup), (e) => notice(`the instructor's scene: ${e.message || e}`));
    return;
  }
  if (!names.includes(setup.scene)) { notice(`this server has no scene ${setup.scene}`); return; }
  const scale = setup.scale ?? state.scale;
  const newImage = setup.scene !== state.scene || scale !== state.scale;
  const maxSpp = state.welcome.limits.max_spp;
  const panes = setup.panes.map((p, i) => newPane(i, { settings: p.settings, target_spp: Math.min(p.target_spp ?? 64, maxSpp) }));
  for (const p of state.panes.slice(panes.length)) send({ type: "remove_pane", pane: p.id });
  const rebuild = panes.length !== state.panes.length;
  state.scene = setup.scene;
  $("scene").value = setup.scene;
  state.scale = scale;
  $("resolution").value = String(scale);
  const wasTime = state.sync === "time";
  state.sync = setup.sync || "none";
  $("sync").value = state.sync;
  if (wasTime && state.sync !== "time") { state.plotX = "spp"; $("plot-x").value = "spp"; }
  if (setup.seconds) { state.timeBudget = setup.seconds; $("time-budget").value = String(setup.seconds); }
  syncChanged();
  state.paused = Boolean(setup.paused);
  state.panes = panes;
  // a class shows the instructor's scene parameters and camera; a lecture step the file's own
  const params = setup.parameters ?? {};
  if (JSON.stringify(params) !== JSON.stringify(state.parameters) || newImage) { state.parameters = params; buildParameters(); }
  state.lookAt = setup.look_at ?? null;
  state.moving = Boolean(setup.moving);
  // a step with a mistake hides it until revealed; a class says whether its instructor has
  state.mistakeHidden = setup.mistake_hidden ?? panes.some((p) => p.settings.mistake);
  if (state.selected >= panes.length) state.selected = 0;
  if (newImage) { clearInspect(); state.view.fitted = true; }
  $("pane-count").value = String(panes.length);
  if (rebuild) buildPanes();
  else { updateHeads(); selectPane(state.selected); }
  sendSync();
  sendAll();
  scheduleStats();
}

/** Show which pane is wrong and which mistake it makes; a class follows its instructor. */
export function revealMistake() {
  if (!state.mistakeHidden || classroom.following) return;
  state.mistakeHidden = false;
  updateHeads();
  selectPane(state.selected);
  scheduleStats();
  updateLectureBar();
  publishClass();
}

/** "pane B: no-cosine" for every pane with a mistake, once revealed. */
function mistakesShown() {
  if (state.mistakeHidden) return "";
  return state.panes.map((p, i) => (p.settings.mistake ? `pane ${PANE_NAMES[i]}: ${p.settings.mistake}` : null)).filter(Boolean).join(", ");
}

// -- the lecture ------------------------------------------------------------------------------
async function loadLecture() {
  try {
    const res = await fetch("/api/lecture", { cache: "no-store" });
    classroom.lecture = res.ok ? await res.json() : null;
  } catch (e) {
    classroom.lecture = null;
  }
  updateLectureBar();
}

export function goStep(i) {
  const lecture = classroom.lecture;
  if (!lecture?.steps.length || !state.welcome) return;
  i = Math.max(0, Math.min(lecture.steps.length - 1, i));
  if (classroom.following) stopFollowing("you stepped through the lecture");
  classroom.step = i;
  showSetup(lecture.steps[i]);
  updateLectureBar();
}

function updateLectureBar() {
  const { lecture, step } = classroom;
  const n = lecture?.steps.length || 0;
  $("lecture-step").textContent = !n ? "no lecture on this server"
    : step === null ? `${lecture.title} — → starts (${n} steps)`
      : `${step + 1} / ${n} · ${lecture.steps[step]?.title ?? ""}`;
  const shown = step !== null && lecture.steps[step]?.panes.some((p) => p.settings?.mistake) ? mistakesShown() : "";
  if (shown) $("lecture-step").textContent += ` — the mistake: ${shown}`;
  $("lecture-prev").disabled = !n || step === null || step === 0;
  $("lecture-next").disabled = !n || step === n - 1;
  for (const id of ["lecture-reveal", "reveal"]) {
    const b = $(id);
    b.disabled = Boolean(classroom.following);
    b.title = classroom.following ? "The instructor reveals it" : "Show which pane is wrong and which rule it breaks (M)";
  }
  $("lecture-reveal").hidden = !state.mistakeHidden;
}

// -- leading a class --------------------------------------------------------------------------
// the part of the page a class shares (server/follow.py ClassState)
function classState() {
  return { scene: state.scene, scale: state.scale, sync: state.sync,
    seconds: state.sync === "time" ? state.timeBudget : undefined,
    panes: state.panes.map((p) => ({ settings: Object.fromEntries(Object.entries(p.settings).filter(([, v]) => v !== null)),
      target_spp: p.target_spp })),
    step: classroom.step ?? undefined, paused: state.paused, mistake_hidden: state.mistakeHidden,
    parameters: state.parameters, look_at: state.lookAt ?? undefined, moving: state.moving };
}

export function publishClass() {
  if (classroom.lead && state.scene) classroom.lead(classState());
}

async function startLeading() {
  try {
    const cls = await openClass();
    classroom.lead = publisher(cls, (text, ended) => {
      notice(text);
      if (ended) { classroom.lead = null; $("class-box").hidden = true; $("class-link").hidden = false; }
    });
    const link = classLink(cls.id);
    $("class-url").value = link;
    $("class-box").hidden = false;
    $("class-link").hidden = true;
    navigator.clipboard?.writeText(link).catch(() => {});
    publishClass();
  } catch (e) {
    notice(`no class link: ${e.message || e}`);
  }
}

// -- following one ----------------------------------------------------------------------------
export function applyClassState(msg) {
  if (!classroom.following) return;
  if (!state.welcome) { classroom.pending = msg; return; }
  classroom.pending = null;
  if (msg.step !== undefined) classroom.step = msg.step;
  showSetup(msg);
  updateLectureBar();
}

function setFollowStatus(text, ok, gone = false) {
  $("follow-status").textContent = text;
  $("follow-bar").classList.toggle("off", !ok);
  if (gone) {             // a link to no class: only the error, nothing to leave or follow again
    classroom.following = null;
    $("follow-toggle").hidden = true;
    updateLectureBar();
  }
}

function startFollowing(id) {
  classroom.following = { id, stop: follow(id, applyClassState, setFollowStatus) };
  $("follow-bar").hidden = false;
  $("follow-toggle").hidden = false;
  $("follow-toggle").textContent = "Leave";
  $("follow-toggle").title = "Leave follow mode and experiment on your own";
  $("class-link").hidden = true;
  updateLectureBar();
}

function stopFollowing(reason) {
  if (!classroom.following) return;
  classroom.following.stop();
  classroom.following = null;
  setFollowStatus(reason ? `on your own: ${reason}` : "on your own", false);
  $("follow-toggle").textContent = "Follow again";
  $("follow-toggle").title = "Show the instructor's page again";
  updateLectureBar();
}

export function wireScreens() {
  const followId = query.get("follow");      // the class of the link this page was opened with
  $("present").addEventListener("click", () => setPresenting(!presenting()));
  $("present-exit").addEventListener("click", () => setPresenting(false));
  $("lecture-prev").addEventListener("click", () => goStep((classroom.step ?? 1) - 1));
  $("lecture-next").addEventListener("click", () => goStep(classroom.step === null ? 0 : classroom.step + 1));
  $("class-link").addEventListener("click", startLeading);
  for (const id of ["lecture-reveal", "reveal"]) $(id).addEventListener("click", revealMistake);
  $("class-url").addEventListener("focus", () => $("class-url").select());
  $("follow-toggle").addEventListener("click", () => (classroom.following ? stopFollowing() : startFollowing(followId)));
  // a follower who changes what is rendered goes on alone (its own listeners ran first)
  document.querySelector("aside.controls").addEventListener("change", (ev) => {
    if (classroom.following && !OWN_CONTROLS.has(ev.target.id)) stopFollowing("you changed a setting");
  });
  setupFolding();
  loadLecture();
  if (followId) startFollowing(followId);
  else if (hasKeptClass()) startLeading();
  window.pathlab.screens = { step: () => classroom.step, following: () => Boolean(classroom.following),
    lecture: () => classroom.lecture, leading: () => Boolean(classroom.lead), go: goStep };
}
