// The sampling lab: pick a routine, draw N samples on the server (GET /api/warptest), and
// show the points, the observed histogram beside the expected counts N·∫_bin pdf, and the
// χ² test's p-value. The same routines and the same test as tests/test_warptest.py. Below,
// the samplers' point sets (GET /api/warptest/samplers): one pixel's passes in one pair.
import { COLORMAPS } from "./colormaps.js";
import { sphereView } from "./sphere.js";

const $ = (id) => document.getElementById(id);
const LUT = COLORMAPS.viridis;
let routines = [];
let sphere = null;            // the 3-D view of directions (sphere.js), on the points canvas
let rerun = null;             // a slider moved: the test again, once it rests
const RERUN_MS = 300;
let latest = 0;               // the newest test asked for: an older answer is not shown

function fmtP(p) {
  if (p === 0) return "< 1e-300";
  return p < 1e-3 ? p.toExponential(2) : p.toFixed(4);
}

function clear(canvas) {
  const ctx = canvas.getContext("2d");
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  return ctx;
}

/** Points in [−1, 1]², on the unit disk (directions projected along z) or the triangle. */
function drawPoints(canvas, points, triangle) {
  const ctx = clear(canvas);
  const s = canvas.width / 2 - 8, c = canvas.width / 2;
  const at = (x, y) => [c + s * x, c - s * y];
  ctx.strokeStyle = "#3a3f47";
  ctx.beginPath();
  if (triangle) {           // barycentrics (b1, b2) drawn as 2b − 1: the triangle (−1,−1) (1,−1) (−1,1)
    ctx.moveTo(...at(-1, -1)); ctx.lineTo(...at(1, -1)); ctx.lineTo(...at(-1, 1)); ctx.closePath();
  } else {
    ctx.arc(c, c, s, 0, 2 * Math.PI);
  }
  ctx.stroke();
  ctx.fillStyle = "#56b4e9";
  const [xs, ys] = points;
  for (let i = 0; i < xs.length; i++) {
    const [px, py] = at(xs[i], ys[i]);
    ctx.fillRect(px - 1, py - 1, 2, 2);
  }
}

/** A point set in [0, 1)² with the grid of its cells (y up). */
function drawUnitPoints(canvas, [xs, ys], [gx, gy]) {
  const ctx = clear(canvas);
  const W = canvas.width, H = canvas.height;
  ctx.strokeStyle = "#2c3036";
  ctx.lineWidth = 1;
  if (gx * gy <= 4096) {
    ctx.beginPath();
    for (let i = 1; i < gx; i++) { const x = Math.round(W * i / gx) + 0.5; ctx.moveTo(x, 0); ctx.lineTo(x, H); }
    for (let j = 1; j < gy; j++) { const y = Math.round(H * j / gy) + 0.5; ctx.moveTo(0, y); ctx.lineTo(W, y); }
    ctx.stroke();
  }
  ctx.fillStyle = "#56b4e9";
  const r = xs.length > 1024 ? 1 : 1.5;
  for (let i = 0; i < xs.length; i++) ctx.fillRect(W * xs[i] - r, H * (1 - ys[i]) - r, 2 * r, 2 * r);
}

function showSamplers(body) {
  $("sampler-verdict").textContent = `${body.title}: passes 0 … ${body.n - 1} of pixel ${body.pixel}, seed ${body.seed}`;
  const plots = $("sampler-plots");
  plots.replaceChildren(...body.sets.map((set) => {
    const fig = document.createElement("figure");
    fig.dataset.sampler = set.sampler;
    fig.dataset.discrepancy = String(set.discrepancy);
    fig.dataset.empty = String(set.empty_cells);
    const canvas = document.createElement("canvas");
    canvas.width = canvas.height = 320;
    canvas.id = `points-${set.sampler}`;
    canvas.setAttribute("aria-label", `${set.sampler} points`);
    const cap = document.createElement("figcaption");
    const d = document.createElement("b");
    d.textContent = `D* = ${set.discrepancy.toFixed(4)}`;
    cap.append(`${set.sampler}: `, d, `, ${set.empty_cells} of ${set.grid[0] * set.grid[1]} cells empty`);
    fig.append(canvas, cap);
    drawUnitPoints(canvas, set.points, set.grid);
    return fig;
  }));
}

async function runSamplers(event) {
  if (event) event.preventDefault();
  const q = new URLSearchParams({ dim: $("sampler-dim").value, n: $("sampler-n").value,
    pixel: $("sampler-pixel").value, seed: $("sampler-seed").value });
  $("sampler-run").disabled = true;
  $("sampler-verdict").textContent = "drawing…";
  try {
    const res = await fetch(`/api/warptest/samplers?${q}`);
    const body = await res.json();
    if (!res.ok) throw new Error(body.detail || res.statusText);
    $("sampler-error").hidden = true;
    showSamplers(body);
  } catch (e) {
    $("sampler-error").textContent = String(e.message || e);
    $("sampler-error").hidden = false;
    $("sampler-verdict").textContent = "no point sets";
  } finally {
    $("sampler-run").disabled = false;
  }
}

function colour(t) {
  const k = 3 * Math.max(0, Math.min(255, Math.round(255 * t)));
  return `rgb(${LUT[k]},${LUT[k + 1]},${LUT[k + 2]})`;
}

/** A grid of counts (rows: the first coordinate's bins) on the colour scale [0, top]. */
function drawGrid(canvas, grid, top) {
  const ctx = clear(canvas);
  const nx = grid.length, ny = grid[0].length;
  const w = canvas.width / ny, h = canvas.height / nx;
  for (let i = 0; i < nx; i++) {
    for (let j = 0; j < ny; j++) {
      ctx.fillStyle = colour(grid[i][j] / top);
      ctx.fillRect(j * w, i * h, Math.ceil(w), Math.ceil(h));
    }
  }
}

/** A discrete distribution (one bar per light) on the scale [0, top]. */
function drawBars(canvas, counts, top, fill) {
  const ctx = clear(canvas);
  const w = canvas.width / counts.length, H = canvas.height - 4;
  ctx.fillStyle = fill;
  counts.forEach((v, i) => {
    const h = H * v / top;
    ctx.fillRect(i * w, canvas.height - h, Math.max(1, w - (w > 3 ? 1 : 0)), h);
  });
}

function show(body) {
  const discrete = body.routine === "light_selection";
  const verdict = $("verdict");
  verdict.textContent = `${body.title}, N = ${body.n}, judged by ${body.pdf}: χ² = ${body.statistic.toFixed(1)}, `
    + `dof = ${body.dof}, p = ${fmtP(body.p_value)} → ${body.passed ? "PASS" : "REJECT"} at α = ${body.alpha}`;
  verdict.className = "verdict " + (body.passed ? "pass" : "reject");
  verdict.dataset.passed = String(body.passed);
  verdict.dataset.p = String(body.p_value);
  const [rem_o, rem_e] = body.remainder;
  $("notes").textContent = [`outside the bins / invalid: observed ${rem_o}, expected ${Math.max(0, rem_e).toFixed(1)}; `
    + `pooled cells: ${body.pooled_cells}`, ...body.notes].join(" — ");
  const flat = [body.observed, body.expected].flat(2);
  const top = Math.max(...flat, 1e-12);
  $("points-figure").hidden = discrete;
  $("sphere-buttons").hidden = !body.directions;
  if (discrete) {
    drawBars($("observed"), body.observed, top, "#56b4e9");
    drawBars($("expected"), body.expected, top, "#e69f00");
    $("expected-caption").textContent = "expected: N · pmf";
    $("axes").textContent = "one bar per light, in the order of the selection table; one scale for both";
  } else {
    if (body.directions) {
      // directions on the sphere, turned by a drag; ωo where the routine has a view angle
      const t = body.parameters.theta_o;
      sphere.show(body.directions, t === undefined ? null : [Math.sin(t * Math.PI / 180), 0, Math.cos(t * Math.PI / 180)]);
      $("points-caption").textContent = `first ${body.directions[0].length} directions on the sphere (drag to turn)`;
    } else {
      drawPoints($("points"), body.points, body.routine === "uniform_triangle");
      $("points-caption").textContent = body.routine === "uniform_triangle"
        ? `first ${body.points[0].length} samples (barycentrics)` : `first ${body.points[0].length} samples`;
    }
    $("expected-caption").textContent = "expected: N · ∫ pdf over each bin";
    drawGrid($("observed"), body.observed, top);
    drawGrid($("expected"), body.expected, top);
    const [a, b] = body.labels, [[x0, x1], [y0, y1]] = body.bounds;
    $("axes").textContent = `histograms: ${a} from ${x0} (top) to ${x1.toFixed(3)} (bottom), `
      + `${b} from ${y0} (left) to ${y1.toFixed(3)} (right); one colour scale for both`;
  }
}

function updateForm() {
  const r = routines.find((x) => x.name === $("routine").value);
  const light = r && r.name === "light_selection";
  $("scene-row").hidden = !light;
  $("policy-row").hidden = !light;
  $("mistake-text").textContent = r ? `wrong pdf: ${r.mistake}` : "";
  buildSliders(r?.parameters ?? []);
}

// a routine's parameters (α, θo, the cone's angle) as sliders; moving one runs the test again
const shown = (v) => Number(v.toPrecision(3)).toString();

function buildSliders(params) {
  $("lab-params").replaceChildren(...params.map((p) => {
    const row = document.createElement("div");
    row.className = "row";
    const id = `param-${p.name}`;
    const label = Object.assign(document.createElement("label"), { htmlFor: id, textContent: p.label });
    const input = Object.assign(document.createElement("input"), { type: "range", id, min: p.minimum, max: p.maximum,
      step: "any", value: p.default });
    input.dataset.name = p.name;
    const out = Object.assign(document.createElement("output"), { htmlFor: id, textContent: shown(p.default) });
    input.addEventListener("input", () => {
      out.textContent = shown(Number(input.value));
      clearTimeout(rerun);
      rerun = setTimeout(() => run(), RERUN_MS);
    });
    row.append(label, input, out);
    return row;
  }));
}

async function run(event) {
  if (event) event.preventDefault();
  const q = new URLSearchParams({ routine: $("routine").value, n: $("count").value,
    seed: $("seed").value, mistake: $("mistake").checked ? "1" : "0" });
  for (const input of $("lab-params").querySelectorAll("input")) q.set(input.dataset.name, shown(Number(input.value)));
  if ($("routine").value === "light_selection") {
    q.set("scene", $("scene").value);
    q.set("policy", $("policy").value);
  }
  $("run").disabled = true;
  $("verdict").textContent = "testing…";
  $("verdict").className = "verdict";
  delete $("verdict").dataset.passed;
  const mine = ++latest;
  try {
    const res = await fetch(`/api/warptest?${q}`);
    const body = await res.json();
    if (mine !== latest) return;
    if (!res.ok) throw new Error(body.detail || res.statusText);
    $("error").hidden = true;
    show(body);
  } catch (e) {
    if (mine !== latest) return;
    $("error").textContent = String(e.message || e);
    $("error").hidden = false;
    $("verdict").textContent = "no result";
  } finally {
    $("run").disabled = false;
  }
}

function options(select, values, label = (v) => v) {
  for (const v of values) {
    const o = document.createElement("option");
    o.value = typeof v === "string" ? v : v.name;
    o.textContent = label(v);
    select.append(o);
  }
}

async function init() {
  const res = await fetch("/api/warptest/routines");
  const info = await res.json();
  routines = info.routines;
  options($("routine"), routines, (r) => r.title);
  options($("scene"), info.scenes);
  options($("policy"), info.policies);
  const count = $("count");
  count.max = info.max_n;
  count.value = info.default_n;
  const wanted = new URLSearchParams(location.search).get("routine");
  if (routines.some((r) => r.name === wanted)) $("routine").value = wanted;
  $("routine").addEventListener("change", updateForm);
  sphere = sphereView($("points"));
  $("from-above").addEventListener("click", () => sphere.fromAbove());
  $("tilted").addEventListener("click", () => sphere.tilted());
  window.pathlab_lab = { sphere: () => sphere.view };
  $("lab-form").addEventListener("submit", run);
  options($("sampler-dim"), Object.keys(info.sampler_dims), (k) => info.sampler_dims[k]);
  $("sampler-n").max = info.sampler_max_n;
  $("sampler-n").value = info.sampler_default_n;
  $("sampler-form").addEventListener("submit", runSamplers);
  updateForm();
  await runSamplers();
  document.body.dataset.ready = "1";
}

init();
