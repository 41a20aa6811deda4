// The statistics beside the images: a table row per pane and the log-log plot of its error
// against spp or render time.

import { $, state, rt, PANE_NAMES, PANE_COLORS } from "./state.js";
import { drawPlot, fitSlope } from "./plot.js";
import { paneTitles } from "./panes.js";
import { presenting } from "./lecture.js";

let statsQueued = false;
export function scheduleStats() {
  if (!statsQueued) { statsQueued = true; requestAnimationFrame(drawStats); }
}

const fmt = (v, digits = 3) => (v === null || v === undefined ? "–" : v >= 1e4 || v < 1e-3 ? v.toExponential(digits - 1) : v.toPrecision(digits));
const fmtRate = (v) => (!v ? "–" : v >= 1e6 ? `${(v / 1e6).toFixed(2)} M` : `${(v / 1e3).toFixed(0)} k`);

// below this many samples a pixel, the rel. σ of a pane is marked and explained under the table
const FEW_SPP = 32;
const FEW_NOTE = `* under ${FEW_SPP} spp: σ is estimated from the samples themselves, and a few samples of `
  + "a heavy-tailed estimator mostly miss its rare bright ones: σ reads low and can rise as samples "
  + "come in (relMSE against the reference does not).";
const fewSamples = (st) => st?.rel_stderr != null && st.spp < FEW_SPP;

function statsRow(pane, i) {
  const r = rt.get(pane.id) || {};
  const st = r.stats;
  const tr = document.createElement("tr");
  tr.dataset.pane = String(pane.id);
  const cells = [PANE_NAMES[i], !st ? "–" : state.sync === "time" ? String(st.spp) : `${st.spp}/${st.target_spp}`, fmtRate(st?.samples_per_second),
    st?.rel_stderr != null ? `${(100 * st.rel_stderr).toPrecision(3)} %${fewSamples(st) ? "*" : ""}` : "–", fmt(st?.relmse),
    r.error ? "error" : st?.state ?? (r.ahead !== null ? "waiting" : "starting")];
  const classes = ["name", "spp", "rate", "relstderr", "relmse", "state"];
  cells.forEach((c, k) => {
    const td = document.createElement("td");
    td.className = classes[k] + (k === 5 ? ` state-${cells[5]}` : "") + (k === 3 && fewSamples(st) ? " few" : "");
    if (k === 3 && fewSamples(st)) td.title = FEW_NOTE;
    if (k === 0) {
      const sw = document.createElement("span");
      sw.className = "swatch";
      Object.assign(sw.style, { display: "inline-block", width: "9px", height: "9px", marginRight: "4px", background: PANE_COLORS[i] });
      td.append(sw);
    }
    td.append(c);
    tr.append(td);
  });
  return tr;
}

function drawStats() {
  statsQueued = false;
  $("stats").tBodies[0].replaceChildren(...state.panes.map(statsRow));
  const note = $("stats-note");
  note.hidden = !state.panes.some((p) => fewSamples(rt.get(p.id)?.stats));
  note.textContent = note.hidden ? "" : FEW_NOTE;
  const withData = state.panes.map((p) => rt.get(p.id)).filter((r) => r && r.history.length);
  const useRef = withData.length > 0 && withData.every((r) => r.info?.has_reference && r.history.some((h) => h[4] != null));
  const xi = state.plotX === "spp" ? 0 : 1;
  const titles = paneTitles();
  const series = state.panes.map((pane, i) => {
    const r = rt.get(pane.id);
    const pts = (r?.history || []).map((h) => [h[xi], useRef ? h[4] : h[3]]).filter(([, y]) => y != null);
    return { label: `${PANE_NAMES[i]}: ${titles[i]}, ${state.sync === "time" ? `${state.timeBudget} s` : `${pane.target_spp} spp`}`, color: PANE_COLORS[i], points: pts };
  });
  $("plot-legend").replaceChildren(...series.filter((s) => s.points.length).map((s) => {
    const li = document.createElement("li");
    const sw = document.createElement("span");
    sw.className = "swatch";
    sw.style.background = s.color;
    li.append(sw, s.label);
    const k = fitSlope(s.points);
    if (k !== null) {
      const b = document.createElement("b");
      b.className = "slope";
      b.title = "the slope of the error against " + (state.plotX === "spp" ? "spp" : "time") + " (log-log least squares): −1 is 1/N";
      b.textContent = `slope ${k.toFixed(2).replace("-", "−")}`;
      li.append(" ", b);
    }
    return li;
  }));
  drawPlot($("plot"), series, { xLabel: state.plotX === "spp" ? "samples per pixel" : "render time (s)",
    yLabel: useRef ? "relMSE vs reference" : "relMSE implied by the variance",
    font: presenting() ? Math.round(Math.max(14, Math.min(24, innerWidth / 80))) : 11 });
}

export function wireStats() {
  $("plot-x").addEventListener("change", () => { state.plotX = $("plot-x").value; scheduleStats(); });
}
