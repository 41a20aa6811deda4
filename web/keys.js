// The keys, as tev's where they can be (E exposure, F fit, N normalise, Shift the reference),
// and the list of them (?).

import { $, state, classroom } from "./state.js";
import { control } from "./connection.js";
import { selectPane } from "./panes.js";
import { fit, normaliseExposure, setExposure, setShowReference, toggleHeatmap, zoomBy } from "./view.js";
import { goStep, presenting, revealMistake, setPresenting } from "./lecture.js";
import { setCameraMode } from "./camera.js";

function toggleHelp(show) {
  const help = $("help");
  help.hidden = show === undefined ? !help.hidden : !show;
  if (!help.hidden) $("help-close").focus();
}

/** A control that keeps the keys while it has the focus. */
function typing(target) {
  return target instanceof HTMLSelectElement || target instanceof HTMLTextAreaElement ||
    (target instanceof HTMLInputElement && !["checkbox", "range", "button"].includes(target.type));
}

// A select hands the keys back once a choice is made (the page ignores keys while a form
// control has the focus), except while the keyboard steps through its options.
const SELECT_KEYS = /^(Arrow|Page|Home$|End$)|^.$/;
let selectKeyAt = -Infinity;

function onSelectKey(ev) {
  if (ev.target instanceof HTMLSelectElement && SELECT_KEYS.test(ev.key)) selectKeyAt = ev.timeStamp;
}

function onChoice(ev) {
  if (ev.target instanceof HTMLSelectElement && ev.timeStamp - selectKeyAt > 500) ev.target.blur();
}

const nextStep = () => goStep(classroom.step === null ? 0 : classroom.step + 1);
const previousStep = () => goStep(classroom.step === null ? 0 : classroom.step - 1);

function onKey(ev) {
  if (ev.key === "Shift") { if (!typing(ev.target)) setShowReference(true); return; }
  if (ev.ctrlKey || ev.metaKey || ev.altKey) return;
  if (ev.key === "Escape") { toggleHelp(false); setPresenting(false); return; }
  if (typing(ev.target)) return;
  const k = ev.key;
  let handled = true;
  if (k === "e") setExposure(state.display.exposure + 0.5);
  else if (k === "E") setExposure(state.display.exposure - 0.5);
  else if (k === "f" || k === "F") fit();
  else if (k === "+" || k === "=") zoomBy(1.25);
  else if (k === "-" || k === "_") zoomBy(1 / 1.25);
  else if (k === "?") toggleHelp();
  else if (k === "r" || k === "R") { setExposure(0); fit(); }
  else if (k === "n" || k === "N") normaliseExposure();
  else if (k === "p" || k === "P") setPresenting(!presenting());
  else if (k === "ArrowRight" && presenting()) nextStep();
  else if (k === "ArrowLeft" && presenting()) previousStep();
  else if (k === " ") control(state.paused ? "resume" : "pause");
  else if (k === "s" || k === "S") control("step");
  else if (k === "h" || k === "H") toggleHeatmap();
  else if (k === "c" || k === "C") setCameraMode(!state.cameraMode);
  else if (k === "m" || k === "M") revealMistake();
  else if (/^[1-6]$/.test(k) && Number(k) <= state.panes.length) selectPane(Number(k) - 1);
  else handled = false;
  if (handled) ev.preventDefault();
}

export function wireKeys() {
  document.addEventListener("keydown", onSelectKey, true);
  document.addEventListener("keydown", onKey);
  document.addEventListener("change", onChoice);
  document.addEventListener("keyup", (ev) => { if (ev.key === "Shift") setShowReference(false); });
  window.addEventListener("blur", () => setShowReference(false));
  $("help-button").addEventListener("click", () => toggleHelp());
  $("help-close").addEventListener("click", () => toggleHelp(false));
  $("help").addEventListener("click", (ev) => { if (ev.target === $("help")) toggleHelp(false); });
  for (const action of ["pause", "resume", "step", "reset"]) $(action).addEventListener("click", () => control(action));
}
