// Binary frames from the server: a 40-byte little-endian header, then H*W*C float16 (or
// float32) values, row 0 at the top, channels interleaved. See server/protocol.py.

export const HEADER_BYTES = 40;
const BUFFER_NAMES = { 0: "mean", 1: "stderr", 2: "reference", 3: "emitted", 4: "direct", 5: "indirect",
  6: "strategy_light", 7: "strategy_bsdf", 8: "weight_light", 9: "weight_bsdf", 10: "flip" };
const BOUNCE_CODES = 16;      // bounce k is code 16 + k

/** The bounces a frame may hold: bounce0 .. bounce(n − 1) (the welcome message's max_bounces). */
export function setBounceBuffers(n) {
  for (let k = 0; k < n; k++) BUFFER_NAMES[BOUNCE_CODES + k] = `bounce${k}`;
}

/** Parse a frame; returns null when it is not one. pixels: Uint16Array (float16 bits) or Float32Array. */
export function parseFrame(buf) {
  if (buf.byteLength < HEADER_BYTES) return null;
  const dv = new DataView(buf);
  if (dv.getUint32(0, false) !== 0x504c4631) return null;   // "PLF1"
  const h = {
    version: dv.getUint8(4), dtype: dv.getUint8(5), channels: dv.getUint8(6),
    buffer: BUFFER_NAMES[dv.getUint8(7)] ?? `buffer${dv.getUint8(7)}`,
    pane: dv.getUint16(8, true), gen: dv.getUint32(12, true), seq: dv.getUint32(16, true),
    width: dv.getUint32(20, true), height: dv.getUint32(24, true), spp: dv.getUint32(28, true),
    seconds: dv.getFloat32(32, true),
  };
  const n = h.width * h.height * h.channels;
  const bytes = h.dtype === 1 ? 2 : 4;
  if (buf.byteLength !== HEADER_BYTES + n * bytes) return null;
  h.half = h.dtype === 1;
  h.pixels = h.half ? new Uint16Array(buf, HEADER_BYTES, n) : new Float32Array(buf, HEADER_BYTES, n);
  return h;
}

// float16 bits -> float32, by table (fast enough for the canvas-2D path and pixel readout)
const HALF = new Float32Array(65536);
for (let h = 0; h < 65536; h++) {
  const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 0x1f, f = h & 0x3ff;
  HALF[h] = e === 0 ? s * f * 2 ** -24 : e === 31 ? (f ? NaN : s * Infinity) : s * (1 + f / 1024) * 2 ** (e - 15);
}

/** The layer's values as a Float32Array (a view when they are float32 already). */
export function toFloat(layer) {
  if (!layer.half) return layer.pixels;
  if (!layer.floats) {
    const src = layer.pixels, out = new Float32Array(src.length);
    for (let i = 0; i < src.length; i++) out[i] = HALF[src[i]];
    layer.floats = out;
  }
  return layer.floats;
}

export function halfToFloat(bits) { return HALF[bits]; }
