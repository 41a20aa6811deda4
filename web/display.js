// Drawing a pane: linear float images in, exposure + sRGB (or an error heatmap) out.
// WebGL2 when the browser has it (the tonemapping runs in the fragment shader), else the
// same arithmetic on a 2D canvas. Both read texels directly: no filtering, so pixels stay
// pixels when zoomed in.

import { toFloat } from "./frames.js";

const MODES = { color: 0, stderr: 1, relstderr: 2, relerr: 3, flip: 4, share: 5, diff: 6, ratio: 7 };
const BACKGROUND = [18, 20, 23];

const VERT = `#version 300 es
in vec2 p;
void main() { gl_Position = vec4(p, 0.0, 1.0); }`;

const FRAG = `#version 300 es
precision highp float;
uniform highp sampler2D u_a;      // the image shown, or the mean for the heatmaps
uniform highp sampler2D u_b;      // the standard error, the reference (FLIP: its map, from the server),
                                  // the other strategy's part (share) or the pane compared with
uniform sampler2D u_lut;
uniform int u_mode;
uniform float u_gain;             // 2^exposure
uniform vec2 u_canvas, u_center, u_size;
uniform float u_zoom, u_lo, u_hi;   // the heatmaps' decades; a comparison's range is u_hi
out vec4 o;
float srgb(float x) { x = clamp(x, 0.0, 1.0); return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055; }
void main() {
  vec2 p = vec2(gl_FragCoord.x, u_canvas.y - gl_FragCoord.y);
  vec2 img = u_center + (p - 0.5 * u_canvas) / u_zoom;
  if (img.x < 0.0 || img.y < 0.0 || img.x >= u_size.x || img.y >= u_size.y) {
    o = vec4(${BACKGROUND.map((c) => (c / 255).toFixed(4)).join(", ")}, 1.0); return;
  }
  ivec2 ij = ivec2(floor(img));
  vec3 a = texelFetch(u_a, ij, 0).rgb;
  if (u_mode == 0) { vec3 c = a * u_gain; o = vec4(srgb(c.r), srgb(c.g), srgb(c.b), 1.0); return; }
  vec3 b = texelFetch(u_b, ij, 0).rgb;
  float t;
  float ma = dot(a, vec3(1.0 / 3.0)), mb = dot(b, vec3(1.0 / 3.0));
  if (u_mode >= 5) {
    // share: a's part of a + b (0 … 1); diff: a − b over ±u_hi; ratio: log2(a / b) over ±u_hi stops
    if (u_mode != 6 && ma <= 0.0 && mb <= 0.0) {
      o = vec4(${BACKGROUND.map((c) => (c / 255).toFixed(4)).join(", ")}, 1.0); return;
    }
    if (u_mode == 5) t = ma / (ma + mb);
    else if (u_mode == 6) t = 0.5 + 0.5 * clamp((ma - mb) / u_hi, -1.0, 1.0);
    else t = mb <= 0.0 ? 1.0 : ma <= 0.0 ? 0.0 : 0.5 + 0.5 * clamp(log2(ma / mb) / u_hi, -1.0, 1.0);
  } else {
    float v;
    if (u_mode == 1) v = (b.r + b.g + b.b) / 3.0;
    else if (u_mode == 2) v = dot(b / sqrt(a * a + 0.01), vec3(1.0 / 3.0));
    else if (u_mode == 4) v = b.r;
    else { vec3 d = a - b; v = sqrt(dot(d * d / (b * b + 0.01), vec3(1.0 / 3.0))); }
    t = clamp((log(max(v, 1e-30)) / log(10.0) - u_lo) / (u_hi - u_lo), 0.0, 1.0);
    if (isnan(v)) t = 1.0;
  }
  o = vec4(texture(u_lut, vec2(t * 255.0 / 256.0 + 0.5 / 256.0, 0.5)).rgb, 1.0);
}`;

/** What a pane shows given its layers: which layers feed the shader, and in which mode.
 * p.compare ({ mode: "diff" | "ratio" }) compares with the layer "compare", another pane's. */
export function choose(layers, p) {
  const main = p.component === "total" ? "mean" : p.component;
  if (p.showReference && p.component === "total" && layers.reference) return { mode: "color", a: "reference" };
  // an MIS weight: the part of the light that the strategy's samples carry (the two add to one)
  const weight = /^weight_(light|bsdf)$/.exec(p.component);
  if (weight) {
    const [mine, other] = weight[1] === "light" ? ["strategy_light", "strategy_bsdf"] : ["strategy_bsdf", "strategy_light"];
    return layers[mine] && layers[other] ? { mode: "share", a: mine, b: other } : null;
  }
  if (p.compare && layers[main] && layers.compare) return { mode: p.compare.mode, a: main, b: "compare", diverging: true };
  // the heatmaps are of the whole image (its statistics), not of a part of it
  if (p.heatmap === "stderr" && layers.stderr && p.component === "total") return { mode: "stderr", a: "stderr", b: "stderr" };
  if (p.heatmap === "relstderr" && layers.stderr && layers.mean && p.component === "total")
    return { mode: "relstderr", a: "mean", b: "stderr" };
  if (p.heatmap === "relerr" && layers.reference && layers.mean && p.component === "total")
    return { mode: "relerr", a: "mean", b: "reference" };
  if (p.heatmap === "flip" && layers.flip && layers.mean && p.component === "total")
    return { mode: "flip", a: "mean", b: "flip" };
  return layers[main] ? { mode: "color", a: main } : null;
}

/** The colour-map position (0 … 1) of a share, difference or ratio of the means a and b
 * (null: no light in either), as the shader computes it. */
export function signedPosition(mode, ma, mb, range) {
  if (mode !== "diff" && ma <= 0 && mb <= 0) return null;
  const clamp = (x) => Math.max(-1, Math.min(1, x));
  if (mode === "share") return ma / (ma + mb);
  if (mode === "diff") return 0.5 + 0.5 * clamp((ma - mb) / range);
  return mb <= 0 ? 1 : ma <= 0 ? 0 : 0.5 + 0.5 * clamp(Math.log2(ma / mb) / range);
}

export function createDisplay(canvas, { allowWebGL = true } = {}) {
  if (allowWebGL) {
    try {
      const gl = canvas.getContext("webgl2", { antialias: false, premultipliedAlpha: false, preserveDrawingBuffer: true });
      if (gl) return new GLDisplay(canvas, gl);
    } catch (e) { /* fall back */ }
  }
  return new CanvasDisplay(canvas);
}

class BaseDisplay {
  constructor(canvas) { this.canvas = canvas; this.layers = {}; }
  setLayer(name, layer) { this.layers[name] = layer; this.version = (this.version || 0) + 1; }
  clear() { this.layers = {}; this.version = (this.version || 0) + 1; }
  resize() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(this.canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * dpr));
    if (this.canvas.width !== w || this.canvas.height !== h) { this.canvas.width = w; this.canvas.height = h; }
    return dpr;
  }
  /** Linear values of a layer at image pixel (x, y), or null. */
  value(name, x, y) {
    const l = this.layers[name];
    if (!l || x < 0 || y < 0 || x >= l.width || y >= l.height) return null;
    const f = toFloat(l), i = (y * l.width + x) * l.channels;
    return Array.from(f.subarray(i, i + l.channels));
  }
}

class GLDisplay extends BaseDisplay {
  constructor(canvas, gl) {
    super(canvas);
    this.kind = "webgl2";
    this.gl = gl;
    const prog = gl.createProgram();
    for (const [type, src] of [[gl.VERTEX_SHADER, VERT], [gl.FRAGMENT_SHADER, FRAG]]) {
      const s = gl.createShader(type);
      gl.shaderSource(s, src);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
      gl.attachShader(prog, s);
    }
    gl.linkProgram(prog);
    if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(prog));
    this.prog = prog;
    this.u = {};
    for (const n of ["u_a", "u_b", "u_lut", "u_mode", "u_gain", "u_canvas", "u_center", "u_size", "u_zoom", "u_lo", "u_hi"])
      this.u[n] = gl.getUniformLocation(prog, n);
    const buf = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, buf);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 3, -1, -1, 3]), gl.STATIC_DRAW);
    this.vao = gl.createVertexArray();
    gl.bindVertexArray(this.vao);
    const loc = gl.getAttribLocation(prog, "p");
    gl.enableVertexAttribArray(loc);
    gl.vertexAttribPointer(loc, 2, gl.FLOAT, false, 0, 0);
    this.textures = {};
    this.lutTex = null;
    this.lutData = null;
  }

  setLayer(name, layer) {
    super.setLayer(name, layer);
    const gl = this.gl;
    let tex = this.textures[name];
    if (!tex) { tex = this.textures[name] = gl.createTexture(); }
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    if (layer.half) gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB16F, layer.width, layer.height, 0, gl.RGB, gl.HALF_FLOAT, layer.pixels);
    else gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB32F, layer.width, layer.height, 0, gl.RGB, gl.FLOAT, layer.pixels);
  }

  clear() {
    super.clear();
    for (const t of Object.values(this.textures)) this.gl.deleteTexture(t);
    this.textures = {};
  }

  _lut(lut) {
    const gl = this.gl;
    if (this.lutData === lut) return;
    if (!this.lutTex) this.lutTex = gl.createTexture();
    const rgba = new Uint8Array(256 * 4);
    for (let i = 0; i < 256; i++) { rgba.set(lut.subarray(3 * i, 3 * i + 3), 4 * i); rgba[4 * i + 3] = 255; }
    gl.bindTexture(gl.TEXTURE_2D, this.lutTex);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, 256, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    this.lutData = lut;
  }

  draw(p) {
    const gl = this.gl, dpr = this.resize();
    gl.viewport(0, 0, this.canvas.width, this.canvas.height);
    const c = choose(this.layers, p);
    if (!c) {
      gl.clearColor(BACKGROUND[0] / 255, BACKGROUND[1] / 255, BACKGROUND[2] / 255, 1);
      gl.clear(gl.COLOR_BUFFER_BIT);
      return null;
    }
    this._lut(c.diverging ? p.divergingLut : p.lut);
    const a = this.layers[c.a];
    gl.useProgram(this.prog);
    gl.bindVertexArray(this.vao);
    gl.activeTexture(gl.TEXTURE0); gl.bindTexture(gl.TEXTURE_2D, this.textures[c.a]);
    gl.activeTexture(gl.TEXTURE1); gl.bindTexture(gl.TEXTURE_2D, this.textures[c.b || c.a]);
    gl.activeTexture(gl.TEXTURE2); gl.bindTexture(gl.TEXTURE_2D, this.lutTex);
    gl.uniform1i(this.u.u_a, 0); gl.uniform1i(this.u.u_b, 1); gl.uniform1i(this.u.u_lut, 2);
    gl.uniform1i(this.u.u_mode, MODES[c.mode]);
    gl.uniform1f(this.u.u_gain, 2 ** p.exposure);
    gl.uniform2f(this.u.u_canvas, this.canvas.width, this.canvas.height);
    gl.uniform2f(this.u.u_center, p.view.cx, p.view.cy);
    gl.uniform2f(this.u.u_size, a.width, a.height);
    gl.uniform1f(this.u.u_zoom, p.view.zoom * dpr);
    gl.uniform1f(this.u.u_lo, p.heatLo);
    gl.uniform1f(this.u.u_hi, c.diverging ? p.compare.range : p.heatHi);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    return c;
  }
}

/** The image that draw(p) shows, at the image's own resolution, as a canvas (null: none). */
export function imageCanvas(layers, p) {
  const d = new CanvasDisplay(document.createElement("canvas"));
  for (const [name, layer] of Object.entries(layers)) d.setLayer(name, layer);
  const c = choose(d.layers, p);
  if (!c) return null;
  d._image(c, p);
  return d.off;
}

function srgb8(x) {
  x = x > 0 ? (x < 1 ? x : 1) : 0;
  return Math.round(255 * (x <= 0.0031308 ? 12.92 * x : 1.055 * Math.pow(x, 1 / 2.4) - 0.055));
}

class CanvasDisplay extends BaseDisplay {
  constructor(canvas) {
    super(canvas);
    this.kind = "canvas2d";
    this.ctx = canvas.getContext("2d");
    this.off = document.createElement("canvas");
    this.cacheKey = null;
  }

  _image(c, p) {
    const a = this.layers[c.a], b = this.layers[c.b || c.a];
    const key = [this.version, c.mode, c.a, c.b, p.exposure, p.heatLo, p.heatHi, p.lut && p.lut.length, p.lutName,
      p.compare?.range].join("|");
    if (key === this.cacheKey) return;
    this.cacheKey = key;
    const W = a.width, H = a.height, n = W * H;
    if (this.off.width !== W || this.off.height !== H) { this.off.width = W; this.off.height = H; }
    const octx = this.off.getContext("2d");
    const img = octx.createImageData(W, H), out = img.data;
    const fa = toFloat(a), fb = toFloat(b);
    if (c.mode === "color") {
      const g = 2 ** p.exposure;
      const table = new Uint8Array(4097);     // sRGB of 0..1 in 4096 steps
      for (let i = 0; i <= 4096; i++) table[i] = srgb8(i / 4096);
      for (let i = 0; i < n; i++) {
        for (let k = 0; k < 3; k++) {
          const v = fa[3 * i + k] * g;
          out[4 * i + k] = v <= 0 ? 0 : v >= 1 ? 255 : (v < 0.01 ? srgb8(v) : table[(v * 4096) | 0]);
        }
        out[4 * i + 3] = 255;
      }
    } else if (MODES[c.mode] >= MODES.share) {
      const lut = c.diverging ? p.divergingLut : p.lut, range = c.diverging ? p.compare.range : 1;
      for (let i = 0; i < n; i++) {
        const j = 3 * i;
        const t = signedPosition(c.mode, (fa[j] + fa[j + 1] + fa[j + 2]) / 3, (fb[j] + fb[j + 1] + fb[j + 2]) / 3, range);
        const li = t === null ? -1 : Math.round(t * 255) * 3;
        for (let k = 0; k < 3; k++) out[4 * i + k] = li < 0 ? BACKGROUND[k] : lut[li + k];
        out[4 * i + 3] = 255;
      }
    } else {
      const lut = p.lut, lo = p.heatLo, span = p.heatHi - p.heatLo;
      for (let i = 0; i < n; i++) {
        let v;
        const j = 3 * i;
        if (c.mode === "stderr") v = (fb[j] + fb[j + 1] + fb[j + 2]) / 3;
        else if (c.mode === "flip") v = fb[j];
        else if (c.mode === "relstderr") {
          v = 0;
          for (let k = 0; k < 3; k++) v += fb[j + k] / Math.sqrt(fa[j + k] * fa[j + k] + 0.01);
          v /= 3;
        } else {
          v = 0;
          for (let k = 0; k < 3; k++) { const d = fa[j + k] - fb[j + k]; v += d * d / (fb[j + k] * fb[j + k] + 0.01); }
          v = Math.sqrt(v / 3);
        }
        let t = (Math.log10(Math.max(v, 1e-30)) - lo) / span;
        t = Number.isNaN(t) ? 1 : t < 0 ? 0 : t > 1 ? 1 : t;
        const li = Math.round(t * 255) * 3;
        out[4 * i] = lut[li]; out[4 * i + 1] = lut[li + 1]; out[4 * i + 2] = lut[li + 2]; out[4 * i + 3] = 255;
      }
    }
    octx.putImageData(img, 0, 0);
  }

  draw(p) {
    const dpr = this.resize(), ctx = this.ctx;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = `rgb(${BACKGROUND.join(",")})`;
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    const c = choose(this.layers, p);
    if (!c) return null;
    this._image(c, p);
    const z = p.view.zoom * dpr;
    ctx.imageSmoothingEnabled = false;
    ctx.setTransform(z, 0, 0, z, this.canvas.width / 2 - p.view.cx * z, this.canvas.height / 2 - p.view.cy * z);
    ctx.drawImage(this.off, 0, 0);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    return c;
  }
}
