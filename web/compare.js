// Compare panes, as tev does: every pane against the pane chosen, as their difference A − B or
// their ratio A / B, in a diverging colour map whose dark middle is "alike". The comparison is
// of what the panes show (the image, or the part of the light chosen under "Show").

import { $, state, rt, PANE_NAMES } from "./state.js";

// the range slider is 10^x: ± that much radiance for a difference, ± that many stops for a ratio
const DEFAULT_RANGE = { diff: -1, ratio: 0 };
const mean3 = (v) => (v[0] + v[1] + v[2]) / 3;
const num = (v) => (Math.abs(v) >= 100 || (v !== 0 && Math.abs(v) < 0.01) ? v.toExponential(2) : v.toPrecision(3));

/** The pane the others are compared against, or null when comparing is off. */
export function comparedWith() {
  const d = state.display;
  return d.compare === "none" ? null : state.panes[Math.min(d.compareWith, state.panes.length - 1)] ?? null;
}

/** How `pane` is drawn when comparing (null: as itself); gives its display the layer of the
 * pane it is compared with, `main` (the layer both show). */
export function compareParams(pane, main) {
  const other = comparedWith();
  if (!other || other.id === pane.id) return null;
  const src = rt.get(other.id)?.display?.layers[main];
  const display = rt.get(pane.id)?.display;
  if (!src || !display) return null;
  if (display.layers.compare !== src) display.setLayer("compare", src);
  const d = state.display, a = PANE_NAMES[state.panes.indexOf(pane)], b = PANE_NAMES[state.panes.indexOf(other)];
  return { mode: d.compare, range: 10 ** d.compareRange, label: d.compare === "diff" ? `${a} − ${b}` : `${a} / ${b}` };
}

/** The comparison's colour scale: ticks for drawLegend and its title. */
export function compareScale() {
  const d = state.display, R = 10 ** d.compareRange, b = PANE_NAMES[state.panes.indexOf(comparedWith())];
  if (d.compare === "diff") {
    return { ticks: [-1, -0.5, 0, 0.5, 1].map((f) => [0.5 + f / 2, f === 0 ? "0" : `${f > 0 ? "+" : "−"}${num(Math.abs(f) * R)}`]),
      title: `difference: each pane − pane ${b} (mean of R, G, B); blue: less light than ${b}, red: more` };
  }
  return { ticks: [-1, -0.5, 0, 0.5, 1].map((f) => [0.5 + f / 2, f === 0 ? "1" : num(2 ** (f * R))]),
    title: `ratio: each pane ÷ pane ${b} (mean of R, G, B), ±${num(R)} stop${R === 1 ? "" : "s"}; blue: darker than ${b}, red: brighter` };
}

/** The hover readout of a compared pixel: both panes' values and their difference or ratio. */
export function compareReadout(pane, shown, x, y) {
  const other = comparedWith();
  const a = rt.get(pane.id).display.value(shown.a, x, y), b = rt.get(pane.id).display.value("compare", x, y);
  if (!a || !b) return "";
  const na = PANE_NAMES[state.panes.indexOf(pane)], nb = PANE_NAMES[state.panes.indexOf(other)];
  const ma = mean3(a), mb = mean3(b);
  const value = shown.mode === "diff" ? `${ma - mb >= 0 ? "+" : ""}${num(ma - mb)}` : mb > 0 ? num(ma / mb) : "∞";
  return `(${x}, ${y})  ${na} ${num(ma)}  ${nb} ${num(mb)}  ${shown.label} = ${value}`;
}

/** The "against pane" choices: the panes there are. */
export function refreshCompareChoices() {
  const sel = $("compare-with"), n = state.panes.length;
  if (sel.options.length !== n) sel.replaceChildren(...[...PANE_NAMES.slice(0, n)].map((name, i) => new Option(name, String(i))));
  state.display.compareWith = Math.min(state.display.compareWith, n - 1);
  sel.value = String(state.display.compareWith);
}

function showRange() {
  const d = state.display, on = d.compare !== "none";
  $("compare-with-row").hidden = !on;
  $("compare-range-row").hidden = !on;
  $("compare-hint").hidden = !on;
  $("compare-range").value = String(d.compareRange);
  $("compare-range-value").textContent = String(d.compareRange);
  $("compare-hint").textContent = d.compare === "diff" ? `range ± ${num(10 ** d.compareRange)} (radiance)`
    : d.compare === "ratio" ? `range ± ${num(10 ** d.compareRange)} stops (× / ÷ ${num(2 ** 10 ** d.compareRange)})` : "";
}

export function wireCompare(redraw) {
  $("compare").addEventListener("change", () => {
    const d = state.display;
    d.compare = $("compare").value;
    if (d.compare !== "none") d.compareRange = DEFAULT_RANGE[d.compare];
    showRange();
    redraw();
  });
  $("compare-with").addEventListener("change", () => { state.display.compareWith = Number($("compare-with").value); redraw(); });
  $("compare-range").addEventListener("input", () => { state.display.compareRange = Number($("compare-range").value); showRange(); redraw(); });
}
