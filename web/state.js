// The page's shared state, in one place: what is rendered and how it is shown (state), what
// the server sent for each pane (rt), and the lecture and class this page steps through or
// follows (classroom). Every other module imports these objects; none keeps shared state of
// its own.

export const $ = (id) => document.getElementById(id);
export const query = new URLSearchParams(location.search);

export const PANE_NAMES = "ABCDEF";
export const PANE_COLORS = ["#e69f00", "#56b4e9", "#009e73", "#cc79a7", "#f0e442", "#d55e00"];   // Okabe–Ito

// every setting's default, from the server's welcome message (form.js fills it)
export const defaults = {};

// a pane's id is its place on the page (0 … 5), as the server knows it
export const newPane = (id, from = {}) => ({ id, settings: { ...defaults, ...(from.settings || {}) },
  target_spp: from.target_spp ?? 64 });

export const state = {
  welcome: null,
  scene: null,
  scale: 1,
  sync: "none",
  timeBudget: 10,
  panes: [newPane(0)],
  selected: 0,
  paused: false,
  display: { exposure: 0, component: "total", bounce: 1, heatmap: "none", lastHeatmap: "relstderr", heatMax: 0,
    colormap: "viridis", showReference: false, compare: "none", compareWith: 0, compareRange: -1 },
  view: { zoom: 1, cx: 0, cy: 0, fitted: true },
  plotX: "spp",
  opened: [],              // scenes this page opened from its own files (opened.js)
  parameters: {},          // the scene's parameters changed: name -> value (parameters.js)
  lookAt: null,            // the camera moved: origin, target, up (9 numbers), or the scene's (camera.js)
  cameraMode: false,       // a drag in the image moves the camera
  moving: false,           // the camera or a parameter is being dragged: preview at low resolution
  inspect: null,           // { pane, result }
  mistakeHidden: false,    // "spot the mistake": which pane is wrong, and how, is not shown yet
};

// pane id -> { gen, width, height, spp, frames, stats, history, display, dom, error, info, ahead }
export const rt = new Map();

export function runtime(id) {
  let r = rt.get(id);
  if (!r) { r = { gen: -1, spp: 0, frames: 0, history: [], stats: null, error: null, info: null, ahead: null }; rt.set(id, r); }
  return r;
}

export const paneById = (id) => state.panes.find((p) => p.id === id);
export const selectedPane = () => state.panes[state.selected];

export const classroom = {
  lecture: null,           // { title, steps } from /api/lecture
  step: null,              // the index of the lecture step shown, or null
  lead: null,              // publish(state) while this page leads a class
  following: null,         // { id, stop } while this page follows a class
  pending: null,           // a class state received before the server's welcome
};

window.pathlab = { state, rt, get displayKind() { return [...rt.values()][0]?.display?.kind; } };
