// A log-log plot of error against spp or seconds, one line per pane, with a 1/N guide.

const DPR = () => window.devicePixelRatio || 1;

function decades(lo, hi) {
  const out = [];
  for (let e = Math.floor(lo); e <= Math.ceil(hi); e++) out.push(e);
  return out;
}

function fmtPow(e) {
  if (e >= 0 && e <= 4) return String(10 ** e);
  if (e === -1) return "0.1";
  if (e === -2) return "0.01";
  return `1e${e}`;
}

/**
 * The slope of log y against log x (least squares), the rate at which the error falls: −1
 * for relMSE ∝ 1/N, steeper where stratified or Sobol samples help. The points are thinned
 * to one per tenth of a decade of x (the last in each), so that the many points of late
 * frames do not outweigh the early ones, and the first pass is left out (its error is what
 * the estimator starts from, not how it falls). null until the points span a factor of 4 in
 * x with at least 4 of them.
 */
export function fitSlope(points) {
  const bins = new Map();
  for (const [x, y] of points) {
    if (!(x > 1 && y > 0 && Number.isFinite(x) && Number.isFinite(y))) continue;
    bins.set(Math.floor(10 * Math.log10(x)), [Math.log10(x), Math.log10(y)]);
  }
  const p = [...bins.values()];
  if (p.length < 4 || p[p.length - 1][0] - p[0][0] < Math.log10(4)) return null;
  const mx = p.reduce((a, q) => a + q[0], 0) / p.length, my = p.reduce((a, q) => a + q[1], 0) / p.length;
  let sxy = 0, sxx = 0;
  for (const [x, y] of p) { sxy += (x - mx) * (y - my); sxx += (x - mx) ** 2; }
  return sxx > 0 ? sxy / sxx : null;
}

/**
 * series: [{label, color, points: [[x, y], ...]}]; xLabel, yLabel: axis titles; font: the
 * text's size in CSS pixels (larger in presentation mode; the margins grow with it).
 */
export function drawPlot(canvas, series, { xLabel, yLabel, font = 11 }) {
  const dpr = DPR();
  const W = Math.max(1, Math.round(canvas.clientWidth * dpr)), H = Math.max(1, Math.round(canvas.clientHeight * dpr));
  if (canvas.width !== W || canvas.height !== H) { canvas.width = W; canvas.height = H; }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  const w = W / dpr, h = H / dpr;
  ctx.clearRect(0, 0, w, h);
  const k = font / 11;
  const m = { l: 46 * k, r: 10 * k, t: 10, b: 34 * k };
  canvas.dataset.font = String(font);
  const pts = series.flatMap((s) => s.points).filter(([x, y]) => x > 0 && y > 0 && Number.isFinite(x) && Number.isFinite(y));
  ctx.font = `${font}px system-ui, sans-serif`;
  ctx.fillStyle = "#a1a8b3";
  if (!pts.length) {
    emptyText(ctx, "the error appears here once a few passes are done", w, h, font);
    return;
  }
  let x0 = Math.log10(Math.min(...pts.map((p) => p[0]))), x1 = Math.log10(Math.max(...pts.map((p) => p[0])));
  let y0 = Math.log10(Math.min(...pts.map((p) => p[1]))), y1 = Math.log10(Math.max(...pts.map((p) => p[1])));
  if (x1 - x0 < 1) { const c = (x0 + x1) / 2; x0 = c - 0.5; x1 = c + 0.5; }
  if (y1 - y0 < 1) { const c = (y0 + y1) / 2; y0 = c - 0.5; y1 = c + 0.5; }
  const pad = 0.05;
  x0 -= (x1 - x0) * pad; x1 += (x1 - x0) * pad; y0 -= (y1 - y0) * pad; y1 += (y1 - y0) * pad;
  const X = (v) => m.l + (Math.log10(v) - x0) / (x1 - x0) * (w - m.l - m.r);
  const Y = (v) => h - m.b - (Math.log10(v) - y0) / (y1 - y0) * (h - m.t - m.b);

  // grid and decade labels
  ctx.strokeStyle = "#2c3036";
  ctx.lineWidth = 1;
  ctx.textAlign = "center";
  for (const e of decades(x0, x1)) {
    if (e < x0 || e > x1) continue;
    const x = X(10 ** e);
    ctx.beginPath(); ctx.moveTo(x, m.t); ctx.lineTo(x, h - m.b); ctx.stroke();
    ctx.fillText(fmtPow(e), x, h - m.b + 13 * k);
  }
  ctx.textAlign = "right";
  for (const e of decades(y0, y1)) {
    if (e < y0 || e > y1) continue;
    const y = Y(10 ** e);
    ctx.beginPath(); ctx.moveTo(m.l, y); ctx.lineTo(w - m.r, y); ctx.stroke();
    ctx.fillText(fmtPow(e), m.l - 4, y + 4 * k);
  }
  ctx.strokeStyle = "#4a505a";
  ctx.strokeRect(m.l, m.t, w - m.l - m.r, h - m.t - m.b);
  ctx.textAlign = "center";
  ctx.fillText(xLabel, (m.l + w - m.r) / 2, h - 6);
  ctx.save();
  ctx.translate(11 * k, (m.t + h - m.b) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.fillText(yLabel, 0, 0);
  ctx.restore();

  ctx.save();
  ctx.beginPath();
  ctx.rect(m.l, m.t, w - m.l - m.r, h - m.t - m.b);
  ctx.clip();
  // the 1/N guide through the first point of the first series that has one
  const first = series.find((s) => s.points.some(([x, y]) => x > 0 && y > 0));
  if (first) {
    const [gx, gy] = first.points.find(([x, y]) => x > 0 && y > 0);
    const a = 10 ** x0, b = 10 ** x1;
    ctx.setLineDash([5, 4]);
    ctx.strokeStyle = "#8a909a";
    ctx.beginPath();
    ctx.moveTo(X(a), Y(gy * gx / a));
    ctx.lineTo(X(b), Y(gy * gx / b));
    ctx.stroke();
    ctx.setLineDash([]);
  }
  for (const s of series) {
    const p = s.points.filter(([x, y]) => x > 0 && y > 0 && Number.isFinite(y));
    if (!p.length) continue;
    ctx.strokeStyle = s.color;
    ctx.fillStyle = s.color;
    ctx.lineWidth = 1.8 * Math.sqrt(k);
    ctx.beginPath();
    p.forEach(([x, y], i) => (i ? ctx.lineTo(X(x), Y(y)) : ctx.moveTo(X(x), Y(y))));
    ctx.stroke();
    for (const [x, y] of p) { ctx.beginPath(); ctx.arc(X(x), Y(y), 2 * Math.sqrt(k), 0, 2 * Math.PI); ctx.fill(); }
  }
  ctx.restore();
  ctx.textAlign = "right";
  ctx.fillStyle = "#8a909a";
  ctx.fillText("dashed: 1/N", w - m.r - 4, m.t + 12 * k);
}

/** A line of text centred in the plot, broken into lines that fit its width. */
function emptyText(ctx, text, w, h, font) {
  const lines = [];
  for (const word of text.split(" ")) {
    const last = lines[lines.length - 1];
    if (last !== undefined && ctx.measureText(`${last} ${word}`).width <= w - 16) lines[lines.length - 1] = `${last} ${word}`;
    else lines.push(word);
  }
  ctx.textAlign = "center";
  lines.forEach((line, i) => ctx.fillText(line, w / 2, h / 2 + (i - (lines.length - 1) / 2) * 1.3 * font));
}

/** The decade ticks of a log scale from 10^lo to 10^hi, as drawLegend takes them. */
export function decadeTicks(lo, hi) {
  const ticks = [];
  for (let e = Math.ceil(lo); e <= hi; e++) ticks.push([(e - lo) / (hi - lo), fmtPow(e) + (e === hi ? "+" : "")]);
  return ticks;
}

/** A colour scale: the colour map as a bar, ticks [[t in 0..1, label], ...] under it. */
export function drawLegend(canvas, lut, ticks) {
  const dpr = DPR();
  const W = Math.round(canvas.clientWidth * dpr) || canvas.width, H = Math.round(canvas.clientHeight * dpr) || canvas.height;
  if (canvas.width !== W || canvas.height !== H) { canvas.width = W; canvas.height = H; }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  const w = W / dpr, h = H / dpr;
  ctx.clearRect(0, 0, w, h);
  const x0 = 16, x1 = w - 16, barH = 10;
  for (let i = 0; i < 256; i++) {
    ctx.fillStyle = `rgb(${lut[3 * i]},${lut[3 * i + 1]},${lut[3 * i + 2]})`;
    ctx.fillRect(x0 + (x1 - x0) * i / 256, 2, (x1 - x0) / 256 + 1, barH);
  }
  ctx.font = "10px system-ui, sans-serif";
  ctx.fillStyle = "#c9ced6";
  for (const [t, label] of ticks) {
    const x = x0 + (x1 - x0) * t;
    ctx.fillRect(x, 2 + barH, 1, 3);
    // the labels at the ends stay inside the scale
    const half = ctx.measureText(label).width / 2;
    ctx.textAlign = x - half < 0 ? "left" : x + half > w ? "right" : "center";
    ctx.fillText(label, ctx.textAlign === "left" ? 0 : ctx.textAlign === "right" ? w : x, barH + 15);
  }
}
