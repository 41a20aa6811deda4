// The path inspector: a pixel's sample paths as tables (vertex by vertex: what was sampled,
// with which pdfs and MIS weights, what Russian roulette decided, what each vertex added)
// and drawn over the image as an SVG overlay in film coordinates.

export const PATH_COLORS = ["#e69f00", "#56b4e9", "#009e73", "#f0e442", "#0072b2", "#d55e00", "#cc79a7", "#ffffff"];
const SVG = "http://www.w3.org/2000/svg";

const num = (v, d = 3) => (v === null || v === undefined ? "–" : typeof v === "number" ?
  (v !== 0 && (Math.abs(v) >= 1e4 || Math.abs(v) < 1e-3) ? v.toExponential(d - 1) : Number(v.toPrecision(d)).toString()) : String(v));
const vec = (a, d = 3) => (Array.isArray(a) ? `(${a.map((v) => num(v, d)).join(", ")})` : "–");
const isZero = (a) => Array.isArray(a) && a.every((v) => v === 0);

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else if (k === "style") Object.assign(e.style, v);
    else e.setAttribute(k, v);
  }
  for (const c of children) if (c !== null && c !== undefined) e.append(c instanceof Node ? c : String(c));
  return e;
}

function line(label, ...parts) {
  return el("div", { class: "vline" }, el("span", { class: "vlabel" }, label), ...parts);
}

// A point's MIS weights, its own strategy's and the other's there (eq. 16.4): they sum to one
// (unless a mistake breaks MIS). own/other: [label, weight].
function weights(own, other) {
  const [a, wa] = own, [b, wb] = other;
  if (wb === null || wb === undefined) return `${a} ${num(wa)}`;
  const sum = wa + wb;
  return el("span", { class: "weights" }, `${a} ${num(wa)} + ${b} ${num(wb)} = `,
    el("span", { class: Math.abs(sum - 1) < 1e-6 ? "" : "occluded" }, num(sum, 4)));
}

const ordinal = (k, n) => (n > 1 ? ` ${k + 1}/${n}` : "");

function lightLine(ls, k = 0, n = 1) {
  if (!ls) return null;
  const pdfs = `p_light ${num(ls.pdf_light)} · p_bsdf ${num(ls.pdf_bsdf)} · `;
  let outcome;
  if (ls.occluded === true) outcome = el("span", { class: "occluded" }, " · occluded");
  else if (ls.occluded === false) outcome = el("span", { class: "added" }, ` · visible → ${vec(ls.added)}`);
  else outcome = el("span", { class: "muted" }, ls.valid === false ? " · no valid sample" : " · no shadow ray");
  if (ls.valid === false) return line(`light${ordinal(k, n)}`, outcome);    // no point, no weights
  return line(`light${ordinal(k, n)}`, pdfs, weights(["w_light", ls.weight], ["w_bsdf", ls.weight_bsdf]), outcome);
}

function foundPart(f) {
  if (!f) return null;
  return el("span", { class: "added" }, ` → Le ${vec(f.emitted)} · `,
    weights(["w_bsdf", f.weight], ["w_light", f.weight_light]));
}

function bsdfLine(bs, k = 0, n = 1) {
  if (!bs) return null;
  const dir = bs.wi ?? bs.direction;
  const head = `ω ${vec(dir, 2)} · ${bs.delta ? "delta (specular)" : `p_bsdf ${num(bs.pdf_bsdf)}`} · f·cos/p ${vec(bs.weight)}`;
  let outcome = null;
  if (bs.continues) outcome = n > 1 ? el("span", { class: "muted" }, " · the path goes on with it") : null;
  else if (bs.found) outcome = foundPart(bs.found);
  else outcome = el("span", { class: "muted" }, bs.escaped ? " · escaped, no light" : " · finds no light");
  return line(`BSDF${ordinal(k, n)}`, head, outcome);
}

function rrLine(rr) {
  if (!rr) return null;
  return line("RR", el("span", { class: rr.survived ? "" : "occluded" }, `continue with q ${num(rr.q)}: ${rr.survived ? "survived (throughput ÷ q)" : "terminated"}`));
}

function emittedLine(v) {
  if (!v.emitted || isZero(v.emitted)) return null;
  return line("Le", `${vec(v.emitted)} × `, weights(["w_bsdf", v.emission_weight], ["w_light", v.emission_weight_light]));
}

// every light sample and BSDF sample of the vertex (older results carry only the first)
const lightsOf = (v) => v.light_samples ?? (v.light_sample ? [v.light_sample] : []);
const bsdfsOf = (v) => v.bsdf_samples ?? (v.bsdf_sample ? [v.bsdf_sample] : []);

/** Fill `container` with the inspector's listing for a result message. */
export function renderInspector(container, result, paneName) {
  container.replaceChildren();
  if (!result) return;
  if (result.error) { container.append(el("p", { class: "error" }, result.error)); return; }
  container.append(el("p", { class: "hint" },
    `pane ${paneName}, pixel (${result.x}, ${result.y}): ${result.paths.length} sample path${result.paths.length === 1 ? "" : "s"}`));
  result.paths.forEach((path, i) => {
    const verts = path.vertices || [];
    const details = el("details", { class: "path", "data-path": String(i) });
    if (i === 0) details.open = true;
    details.append(el("summary", {},
      el("span", { class: "swatch", style: { background: PATH_COLORS[i % PATH_COLORS.length] } }),
      `path ${i + 1}: L = ${vec(path.radiance)} · ${verts.length} vert${verts.length === 1 ? "ex" : "ices"}${path.escaped ? " · escaped" : ""}`));
    const list = el("ol", { class: "vertices" });
    for (const v of verts) {
      list.append(el("li", { class: "vertex" },
        el("div", { class: "vhead" }, el("b", {}, `#${v.depth} ${v.material ?? ""}`), ` at ${vec(v.position, 3)}`,
          el("span", { class: isZero(v.added) ? "muted" : "added" }, ` adds ${vec(v.added)}`)),
        emittedLine(v),
        ...lightsOf(v).map((ls, k, all) => lightLine(ls, k, all.length)),
        ...bsdfsOf(v).map((bs, k, all) => bsdfLine(bs, k, all.length)), rrLine(v.rr)));
    }
    if (path.sky) list.append(el("li", { class: "vertex" }, line("sky", `${vec(path.sky.added)} × `,
      weights(["w_bsdf", path.sky.weight], ["w_light", path.sky.weight_light]))));
    details.append(list);
    container.append(details);
  });
}

const finitePt = (p) => Array.isArray(p) && p.length >= 2 && Number.isFinite(p[0]) && Number.isFinite(p[1]);

/** Draw the paths over a pane. toScreen maps film coordinates to the overlay's CSS pixels. */
export function drawPaths(svg, result, toScreen) {
  svg.replaceChildren();
  if (!result || !result.paths) return;
  const mk = (tag, attrs) => {
    const e = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
    svg.append(e);
    return e;
  };
  result.paths.forEach((path, i) => {
    const color = PATH_COLORS[i % PATH_COLORS.length];
    const g = [];
    if (finitePt(path.camera_screen)) g.push(toScreen(path.camera_screen));
    for (const v of path.vertices || []) if (finitePt(v.screen)) g.push(toScreen(v.screen));
    if (g.length > 1) mk("polyline", { points: g.map((p) => p.join(",")).join(" "), fill: "none", stroke: color, "stroke-width": 1.6, "stroke-opacity": 0.95, class: "path-line", "data-path": i });
    for (const v of path.vertices || []) {
      if (!finitePt(v.screen)) continue;
      const [x, y] = toScreen(v.screen);
      for (const ls of lightsOf(v)) {
        if (!finitePt(ls.screen)) continue;
        const [lx, ly] = toScreen(ls.screen);
        mk("line", { x1: x, y1: y, x2: lx, y2: ly, stroke: ls.occluded ? "#f07167" : "#f0e442", "stroke-width": 1.2, "stroke-dasharray": ls.occluded ? "2 3" : "5 3", class: "light-line" });
      }
      mk("circle", { cx: x, cy: y, r: 3.5, fill: color, stroke: "#000", "stroke-width": 0.8, class: "vertex" });
    }
    if (finitePt(path.camera_screen)) {
      const [cx, cy] = toScreen(path.camera_screen);
      mk("rect", { x: cx - 4, y: cy - 4, width: 8, height: 8, fill: "none", stroke: "#fff", "stroke-width": 1.2 });
    }
  });
}
