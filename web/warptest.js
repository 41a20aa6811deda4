// The sampling lab: pick a routine, draw N samples on the server (GET /api/warptest), and
// show the points, the observed histogram beside the expected counts N·∫_bin pdf, and the
// χ² test's p-value. The same routines and the same test as tests/test_sampling.py.
import { COLORMAPS } from "./colormaps.js";

const $ = (id) => document.getElementById(id);
const LUT = COLORMAPS.viridis;
let routines = [];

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
  if (discrete) {
    drawBars($("observed"), body.observed, top, "#56b4e9");
    drawBars($("expected"), body.expected, top, "#e69f00");
    $("expected-caption").textContent = "expected: N · pmf";
    $("axes").textContent = "one bar per light, in the order of the selection table; one scale for both";
  } else {
    drawPoints($("points"), body.points, body.routine === "uniform_triangle");
    $("points-caption").textContent = body.routine === "uniform_triangle"
      ? `first ${body.points[0].length} samples (barycentrics)` : `first ${body.points[0].length} samples, seen from above (x, y)`;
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
}

async function run(event) {
  if (event) event.preventDefault();
  const q = new URLSearchParams({ routine: $("routine").value, n: $("count").value,
    seed: $("seed").value, mistake: $("mistake").checked ? "1" : "0" });
  if ($("routine").value === "light_selection") {
    q.set("scene", $("scene").value);
    q.set("policy", $("policy").value);
  }
  $("run").disabled = true;
  $("verdict").textContent = "testing…";
  $("verdict").className = "verdict";
  delete $("verdict").dataset.passed;
  try {
    const res = await fetch(`/api/warptest?${q}`);
    const body = await res.json();
    if (!res.ok) throw new Error(body.detail || res.statusText);
    $("error").hidden = true;
    show(body);
  } catch (e) {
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
  $("lab-form").addEventListener("submit", run);
  updateForm();
  document.body.dataset.ready = "1";
}

init();
