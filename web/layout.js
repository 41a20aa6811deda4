// How the page fits its screen: the pane grid's columns, and on narrow screens (phones) the
// images at full width with the control sections folded.

import { $, state, rt } from "./state.js";

export const NARROW = matchMedia("(max-width: 700px)");

export function imageSize() {
  for (const p of state.panes) {
    const info = rt.get(p.id)?.info;
    if (info) return [info.width, info.height];
  }
  return null;
}
/** Columns of the pane grid: the layout that shows the images largest. Six panes stay in
 * rows of three (the 1 / 4 / 16 spp figure: off above, on below). */
export function layoutPanes() {
  const n = state.panes.length, host = $("panes");
  const [iw, ih] = imageSize() || [1, 1];
  if (NARROW.matches) return layoutNarrow(host, n, iw, ih);
  host.classList.remove("many");
  const W = host.clientWidth || 800, H = host.clientHeight || 600;
  let best = 1, bestZoom = -1;
  for (let cols = 1; cols <= n; cols++) {
    if (n === 6 && cols !== 3 && cols !== 6) continue;
    const rows = Math.ceil(n / cols);
    const z = Math.min(W / cols / iw, (H / rows - 26) / ih);
    if (z > bestZoom * 1.02) { bestZoom = z; best = cols; }
  }
  const cols = `repeat(${best}, minmax(0, 1fr))`;
  if (host.style.gridTemplateColumns !== cols) host.style.gridTemplateColumns = cols;
  return undefined;
}

/** Narrow screens: the images at the page's full width (stacked; four in two columns, six in
 * rows of three), each as tall as its width makes it, under a title that wraps. */
function layoutNarrow(host, n, iw, ih) {
  const cols = n <= 3 ? 1 : n === 4 ? 2 : 3;
  const template = `repeat(${cols}, minmax(0, 1fr))`;
  if (host.style.gridTemplateColumns !== template) host.style.gridTemplateColumns = template;
  host.style.setProperty("--aspect", `${iw} / ${ih}`);
  host.classList.toggle("many", cols > 1);
}

/** The sections of the controls and the statistics fold on narrow screens (statistics and
 * the inspector open, the rest folded at first); on wider ones they are always open. */
export function setupFolding() {
  const sections = [...document.querySelectorAll(".controls > fieldset, .sidebar > section")];
  const head = (sec) => sec.querySelector(":scope > legend, :scope > h2");
  const setFolded = (sec, folded) => {
    sec.classList.toggle("folded", folded);
    head(sec).setAttribute("aria-expanded", String(!folded));
  };
  for (const sec of sections) {
    sec.classList.add("foldable");
    const h = head(sec);
    h.addEventListener("click", (ev) => {
      if (NARROW.matches && !ev.target.closest("select, input, button")) setFolded(sec, !sec.classList.contains("folded"));
    });
    h.addEventListener("keydown", (ev) => {
      if (!NARROW.matches || ev.target !== h || (ev.key !== "Enter" && ev.key !== " ")) return;
      ev.preventDefault();
      ev.stopPropagation();
      setFolded(sec, !sec.classList.contains("folded"));
    });
  }
  const apply = () => {
    for (const sec of sections) {
      const h = head(sec);
      if (NARROW.matches) {
        h.tabIndex = 0;
        h.setAttribute("role", "button");
        setFolded(sec, sec.id !== "stats-section" && sec.id !== "inspector");
      } else {
        for (const a of ["tabindex", "role", "aria-expanded"]) h.removeAttribute(a);
        sec.classList.remove("folded");
      }
    }
  };
  NARROW.addEventListener("change", () => { apply(); layoutPanes(); });
  apply();
}
